// Readers of ROS recordings, no ROS installation needed: MCAP (chunks
// uncompressed, lz4, zstd), rosbag2 sqlite3 (.db3, with or without the
// message_definitions table, zstd file or message compression) and ROS 1 bag
// v2.0 (chunks none, bz2, lz4). Every reader streams: at most one chunk (or
// one message) is held in memory, and every length read from the file is
// checked against the bytes left and against the limits in bag_limits.h
// before anything is allocated. Errors are one line naming the file and what
// is wrong.
//
// Units & frames: times are int64 nanoseconds since the Unix epoch (the
// recorder's clock); payloads are the serialized bytes as recorded.
#ifndef ODOCAL_BAG_BAG_READER_H_
#define ODOCAL_BAG_BAG_READER_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace odocal::bag {

enum class BagFormat { kMcap, kRos2Sqlite, kRos1 };

// "mcap", "ros2-sqlite3", "ros1".
const char* BagFormatName(BagFormat format);

// One topic as recorded (an MCAP channel, a rosbag2 topic, a ROS 1
// connection).
struct Connection {
  int id = 0;
  // "/joint_states".
  std::string topic;
  // "sensor_msgs/msg/JointState" (ROS 2) or "sensor_msgs/JointState" (ROS 1).
  std::string type;
  // "cdr" or "ros1".
  std::string message_encoding;
  // "ros2msg", "ros1msg", or "" when the file stores no definition.
  std::string schema_encoding;
  // Full definition text (with dependent types, ROS style "===" separators),
  // "" when none.
  std::string schema;
};

// Log times are nanoseconds since 1970 in [0, kMaxLogTimeNs]: the readers
// refuse a message stamped outside (MCAP stores u64, rosbag2 i64), so a
// time never prints negative.
constexpr int64_t kMaxLogTimeNs = std::numeric_limits<int64_t>::max();
// "log time N ns is beyond 2262-04-11 (2^63 - 1 ns since 1970)".
std::string LogTimeBeyondInt64(uint64_t log_time_ns);

struct Message {
  int connection_id = 0;
  // The recorder's receive time, in [0, kMaxLogTimeNs].
  int64_t log_time_ns = 0;
  // Serialized payload; valid only during the visit call.
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct TopicSummary {
  int connection_id;
  int64_t count;
  int64_t first_ns;
  int64_t last_ns;
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual BagFormat format() const = 0;
  virtual const std::vector<Connection>& connections() const = 0;
  // Streams every message (file order; sqlite3: by timestamp), bounded
  // memory (one chunk at a time). 'visit' returns false to stop early.
  // False + 'error' (one line naming the file and what is wrong) on corrupt
  // input.
  virtual bool ReadMessages(const std::function<bool(const Message&)>& visit,
                            std::string* error) = 0;
};

// What the first bytes of a file say it is, as a recording: the one reading
// of the magic bytes, for OpenBag and for the input detector
// (odocal/input.h). kRos1OtherVersion: "#ROSBAG V" but not 2.0; kZstd: a
// zstd frame (a compressed file of a rosbag2 directory).
enum class BagMagic { kNone, kMcap, kRos1, kRos1OtherVersion, kSqlite3, kZstd };
BagMagic DetectBagMagic(const uint8_t* bytes, size_t size);
// The one line OpenBag gives for kRos1OtherVersion, kZstd and kNone, after
// "<file>: ".
std::string BagMagicProblem(BagMagic magic);

// Opens a .mcap file, a rosbag2 directory (metadata.yaml + .db3 files, or
// .mcap files), a single .db3 file, or a ROS 1 .bag (format from the magic
// bytes / directory). nullptr + error when not a bag or corrupt header.
std::unique_ptr<BagReader> OpenBag(const std::filesystem::path& path,
                                   std::string* error);

// One pass: per-connection counts and time spans (for `odocal bag-info`).
bool SummarizeBag(BagReader* reader,
                  std::vector<TopicSummary>* summary,
                  std::string* error);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_BAG_READER_H_
