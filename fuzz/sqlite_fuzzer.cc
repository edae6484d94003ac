// libFuzzer target: the SqliteReader (src/odocal/bag/sqlite_reader.h) on
// arbitrary bytes written to a file, then every message decoded
// (fuzz/bag_fuzzer.h). Seeds: fuzz/corpus/sqlite_fuzzer, written by others'
// code (fuzz/make_bag_seeds.py).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bag_fuzzer.h"
#include "odocal/bag/sqlite_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = odocal::fuzz::WriteInput("fuzz.db3", data, size);
  std::string error;
  // An odd size reads the payloads as zstd frames (compression_mode:
  // message), an even one as plain CDR.
  auto reader = odocal::bag::SqliteReader::Open(
      path, "fuzz.db3", /*zstd_messages=*/size % 2 == 1, &error);
  if (reader != nullptr) odocal::fuzz::ReadAndDecode(reader.get());
  return 0;
}
