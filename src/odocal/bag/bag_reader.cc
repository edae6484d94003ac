#include "odocal/bag/bag_reader.h"

#include <cstring>
#include <map>
#include <system_error>

#include "odocal/bag/bag_file.h"
#include "odocal/bag/mcap_reader.h"
#include "odocal/bag/ros1_reader.h"
#include "odocal/bag/rosbag2_directory.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

bool StartsWith(const uint8_t* bytes, size_t size, const char* prefix) {
  const size_t n = std::strlen(prefix);
  return size >= n && std::memcmp(bytes, prefix, n) == 0;
}

}  // namespace

std::string LogTimeBeyondInt64(uint64_t log_time_ns) {
  return "log time " + std::to_string(log_time_ns) +
         " ns is beyond 2262-04-11 (2^63 - 1 ns since 1970), not a receive "
         "time";
}

const char* BagFormatName(BagFormat format) {
  switch (format) {
    case BagFormat::kMcap:
      return "mcap";
    case BagFormat::kRos2Sqlite:
      return "ros2-sqlite3";
    case BagFormat::kRos1:
      return "ros1";
  }
  return "unknown";
}

BagMagic DetectBagMagic(const uint8_t* bytes, size_t size) {
  if (size >= 5 && bytes[0] == 0x89 &&
      StartsWith(bytes + 1, size - 1, "MCAP")) {
    return BagMagic::kMcap;
  }
  if (StartsWith(bytes, size, "#ROSBAG V2.0\n")) return BagMagic::kRos1;
  if (StartsWith(bytes, size, "#ROSBAG V")) return BagMagic::kRos1OtherVersion;
  if (StartsWith(bytes, size, "SQLite format 3")) return BagMagic::kSqlite3;
  if (size >= 4 && bytes[0] == 0x28 && bytes[1] == 0xB5 && bytes[2] == 0x2F &&
      bytes[3] == 0xFD) {
    return BagMagic::kZstd;
  }
  return BagMagic::kNone;
}

std::string BagMagicProblem(BagMagic magic) {
  switch (magic) {
    case BagMagic::kRos1OtherVersion:
      return "a ROS 1 bag of a version other than 2.0 (only bag format 2.0 "
             "is supported)";
    case BagMagic::kZstd:
      return "a zstd-compressed file; open the rosbag2 directory, whose "
             "metadata.yaml says how it is compressed";
    case BagMagic::kNone:
      return "not a bag (neither MCAP, rosbag2 sqlite3, nor ROS 1 bag 2.0)";
    case BagMagic::kMcap:
    case BagMagic::kRos1:
    case BagMagic::kSqlite3:
      break;
  }
  return "";
}

std::unique_ptr<BagReader> OpenBag(const std::filesystem::path& path,
                                   std::string* error) {
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) {
    return OpenRosbag2Directory(path, error);
  }
  BagFile file;
  if (!file.Open(path, error)) return nullptr;
  uint8_t magic[16] = {};
  const size_t n = file.size() < sizeof(magic) ? file.size() : sizeof(magic);
  file.ReadAt(0, n, magic);
  const BagMagic kind = DetectBagMagic(magic, n);
  switch (kind) {
    case BagMagic::kMcap:
      return McapReader::Open(path, error);
    case BagMagic::kRos1:
      return Ros1Reader::Open(path, error);
    case BagMagic::kSqlite3:
      return OpenDb3File(path, error);
    case BagMagic::kRos1OtherVersion:
    case BagMagic::kZstd:
    case BagMagic::kNone:
      break;
  }
  Fail(error, file.name() + ": " + BagMagicProblem(kind));
  return nullptr;
}

bool SummarizeBag(BagReader* reader,
                  std::vector<TopicSummary>* summary,
                  std::string* error) {
  std::map<int, size_t> index;
  summary->clear();
  for (const Connection& connection : reader->connections()) {
    index[connection.id] = summary->size();
    summary->push_back({connection.id, 0, 0, 0});
  }
  return reader->ReadMessages(
      [&](const Message& message) {
        const auto it = index.find(message.connection_id);
        if (it == index.end()) return true;
        TopicSummary& topic = (*summary)[it->second];
        if (topic.count == 0 || message.log_time_ns < topic.first_ns) {
          topic.first_ns = message.log_time_ns;
        }
        if (topic.count == 0 || message.log_time_ns > topic.last_ns) {
          topic.last_ns = message.log_time_ns;
        }
        ++topic.count;
        return true;
      },
      error);
}

}  // namespace odocal::bag
