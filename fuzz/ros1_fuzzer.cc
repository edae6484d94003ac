// libFuzzer target: the Ros1Reader (src/odocal/bag/ros1_reader.h) on arbitrary
// bytes written to a file, then every message decoded (fuzz/bag_fuzzer.h).
// Seeds: fuzz/corpus/ros1_fuzzer, written by others' code
// (fuzz/make_bag_seeds.py).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bag_fuzzer.h"
#include "odocal/bag/ros1_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = odocal::fuzz::WriteInput("fuzz.bag", data, size);
  std::string error;
  auto reader = odocal::bag::Ros1Reader::Open(path, &error);
  if (reader != nullptr) odocal::fuzz::ReadAndDecode(reader.get());
  return 0;
}
