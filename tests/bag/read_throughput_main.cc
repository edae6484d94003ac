// Measures how fast the bag readers stream a recording (docs/performance.md
// "Reading bags"): reads every message of BAG, decodes every message of the
// topics given (all when none are), and prints the file size, the messages,
// the wall time and the throughput. Run it under /usr/bin/time -v for the
// peak memory.
//
// Usage: bag_read_throughput BAG [TOPIC...]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <system_error>

#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"

namespace {

uint64_t BagBytes(const std::filesystem::path& path) {
  std::error_code code;
  if (!std::filesystem::is_directory(path, code)) {
    return std::filesystem::file_size(path, code);
  }
  uint64_t bytes = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(path, code)) {
    if (entry.is_regular_file(code)) bytes += entry.file_size(code);
  }
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  using odocal::bag::Connection;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s BAG [TOPIC...]\n", argv[0]);
    return 2;
  }
  const std::set<std::string> topics(argv + 2, argv + argc);
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  auto reader = odocal::bag::OpenBag(argv[1], &error);
  if (reader == nullptr) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 3;
  }
  std::map<int, std::unique_ptr<odocal::bag::MessageDecoder>> decoders;
  for (const Connection& c : reader->connections()) {
    if (!topics.empty() && topics.count(c.topic) == 0) continue;
    if (!odocal::bag::MessageDecoder::Create(c, &decoders[c.id], &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 3;
    }
  }
  int64_t messages = 0;
  int64_t decoded = 0;
  uint64_t payload_bytes = 0;
  odocal::bag::Value value;
  const bool ok = reader->ReadMessages(
      [&](const odocal::bag::Message& m) {
        ++messages;
        payload_bytes += m.size;
        const auto decoder = decoders.find(m.connection_id);
        if (decoder == decoders.end()) return true;
        ++decoded;
        return decoder->second->Decode(m.data, m.size, &value, &error);
      },
      &error);
  if (!ok || !error.empty()) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 3;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  const double file_mb = static_cast<double>(BagBytes(argv[1])) / 1e6;
  std::printf(
      "format %s: %.1f MB file, %lld messages (%.1f MB payload), %lld "
      "decoded, %.2f s, %.0f MB/s\n",
      odocal::bag::BagFormatName(reader->format()),
      file_mb,
      static_cast<long long>(messages),  // NOLINT(runtime/int): printf.
      static_cast<double>(payload_bytes) / 1e6,
      static_cast<long long>(decoded),  // NOLINT(runtime/int): printf.
      seconds,
      file_mb / seconds);
  return 0;
}
