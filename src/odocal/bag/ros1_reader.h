// The ROS 1 bag v2.0 reader (http://wiki.ros.org/Bags/Format/2.0): the
// connections from the index section at the bag header's index_pos, the
// messages from a linear scan of the chunks (compression none, bz2, lz4),
// one chunk in memory at a time. A bag that was never indexed (index_pos 0,
// the recorder was killed) is refused: `rosbag reindex` repairs it.
//
// Units & frames: receive times in nanoseconds (ROS 1 secs + nsecs).
#ifndef ODOCAL_BAG_ROS1_READER_H_
#define ODOCAL_BAG_ROS1_READER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "odocal/bag/bag_file.h"
#include "odocal/bag/bag_reader.h"
#include "odocal/bag/byte_cursor.h"

namespace odocal::bag {

class Ros1Reader : public BagReader {
 public:
  static std::unique_ptr<Ros1Reader> Open(const std::filesystem::path& path,
                                          std::string* error);

  BagFormat format() const override { return BagFormat::kRos1; }
  const std::vector<Connection>& connections() const override {
    return connections_;
  }
  bool ReadMessages(const std::function<bool(const Message&)>& visit,
                    std::string* error) override;

 private:
  // A record's header fields ("name=value", value binary) by name.
  using Fields = std::map<std::string_view, std::string_view>;

  Ros1Reader() = default;
  bool ReadConnections(std::string* error);
  bool ReadConnection(const Fields& header,
                      const uint8_t* data,
                      size_t size,
                      std::string* error);
  // Visits the records of one chunk; sets '*stopped' when 'visit' did.
  bool ScanChunk(uint64_t offset,
                 const Fields& header,
                 const std::function<bool(const Message&)>& visit,
                 bool* stopped,
                 std::string* error);
  bool VisitMessage(const Fields& header,
                    const uint8_t* data,
                    size_t size,
                    const std::function<bool(const Message&)>& visit,
                    bool* stopped,
                    std::string* error);
  std::string Where(uint64_t offset) const;

  BagFile file_;
  uint64_t data_start_ = 0;  // After the bag header record.
  uint64_t index_pos_ = 0;
  std::map<uint32_t, size_t> connection_index_;  // conn -> connections_.
  std::vector<Connection> connections_;
  std::vector<uint8_t> header_;
  std::vector<uint8_t> data_;
  std::vector<uint8_t> records_;
};

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_ROS1_READER_H_
