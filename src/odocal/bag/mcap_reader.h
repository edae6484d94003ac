// The MCAP reader (https://mcap.dev/spec): a linear scan of the data section,
// one chunk in memory at a time. Chunks may be uncompressed, "lz4" (frame
// format) or "zstd"; a chunk's uncompressed_crc and the DataEnd
// data_section_crc are checked when the writer set them (non-zero). Channels
// and schemas come from the summary section, or, when the file has none,
// from a first pass over the data section.
//
// Units & frames: log times in nanoseconds as recorded.
#ifndef ODOCAL_BAG_MCAP_READER_H_
#define ODOCAL_BAG_MCAP_READER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "odocal/bag/bag_file.h"
#include "odocal/bag/bag_reader.h"
#include "odocal/bag/byte_cursor.h"

namespace odocal::bag {

class McapReader : public BagReader {
 public:
  // nullptr + error when the file is not MCAP or its header, footer or
  // summary is corrupt.
  static std::unique_ptr<McapReader> Open(const std::filesystem::path& path,
                                          std::string* error);

  BagFormat format() const override { return BagFormat::kMcap; }
  const std::vector<Connection>& connections() const override {
    return connections_;
  }
  bool ReadMessages(const std::function<bool(const Message&)>& visit,
                    std::string* error) override;

 private:
  // Called with each record's opcode and content; false stops the scan
  // ('*error' set when it is an error).
  using RecordVisitor = std::function<bool(uint8_t, ByteCursor*)>;

  McapReader() = default;
  bool ReadSummary(bool* has_channels, std::string* error);
  // Records of the data section, those inside chunks included, in file
  // order; sets '*stopped' when the visitor stopped early.
  bool ScanDataSection(const RecordVisitor& visitor,
                       bool* stopped,
                       std::string* error);
  bool ScanChunk(uint64_t offset,
                 ByteCursor* content,
                 const RecordVisitor& visitor,
                 bool* stopped,
                 std::string* error);
  bool ReadSchemaOrChannel(uint8_t opcode,
                           ByteCursor* content,
                           std::string* error);
  std::string Where(uint64_t offset) const;

  BagFile file_;
  uint64_t data_end_ = 0;  // Where the summary (or the footer) starts.
  std::map<int, Connection> schemas_;    // By schema id (type, encodings).
  std::map<int, size_t> channel_index_;  // Channel id -> connections_ index.
  std::vector<Connection> connections_;
  std::vector<uint8_t> chunk_;
  std::vector<uint8_t> records_;
};

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_MCAP_READER_H_
