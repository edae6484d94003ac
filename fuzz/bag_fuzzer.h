// Shared by the bag reader fuzzers (mcap_fuzzer.cc, sqlite_fuzzer.cc,
// ros1_fuzzer.cc): the input is written to a file (the readers read files),
// opened with the reader under test, and every message is read and decoded
// with a decoder made from the definitions the file stores, as `odocal
// import` does. Must never crash, hang, leak or trip ASan/UBSan; any input
// either reads or fails with one line.
#ifndef ODOCAL_FUZZ_BAG_FUZZER_H_
#define ODOCAL_FUZZ_BAG_FUZZER_H_

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"

namespace odocal::fuzz {

// A file in a private temporary directory holding the current input.
inline std::string WriteInput(const char* name,
                              const uint8_t* data,
                              size_t size) {
  static std::string* dir = nullptr;
  if (dir == nullptr) {
    char pattern[] = "/tmp/odocal-bag-fuzz-XXXXXX";
    if (::mkdtemp(pattern) == nullptr) abort();
    dir = new std::string(pattern);
  }
  const std::string path = *dir + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) abort();
  std::fclose(file);
  return path;
}

// Reads and decodes every message of 'reader'; the result does not matter,
// only that each step returns.
inline void ReadAndDecode(bag::BagReader* reader) {
  std::map<int, std::unique_ptr<bag::MessageDecoder>> decoders;
  for (const bag::Connection& connection : reader->connections()) {
    std::string error;
    std::unique_ptr<bag::MessageDecoder> decoder;
    if (bag::MessageDecoder::Create(connection, &decoder, &error)) {
      decoders[connection.id] = std::move(decoder);
    }
  }
  std::string error;
  int messages = 0;
  reader->ReadMessages(
      [&](const bag::Message& message) {
        const auto it = decoders.find(message.connection_id);
        if (it != decoders.end()) {
          bag::Value value;
          std::string decode_error;
          it->second->Decode(message.data, message.size, &value, &decode_error);
        }
        return ++messages < 10000;
      },
      &error);
}

}  // namespace odocal::fuzz

#endif  // ODOCAL_FUZZ_BAG_FUZZER_H_
