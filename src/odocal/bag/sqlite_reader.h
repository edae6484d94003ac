// The rosbag2 sqlite3 storage reader (one .db3 file): topics from the
// 'topics' table, definitions from 'message_definitions' when the file has
// that table (rosbag2 since Iron), none otherwise (then MessageDecoder uses
// its built-in definitions), and messages in timestamp order, streamed row
// by row. With compression_mode: message each payload is a zstd frame,
// decompressed into a buffer bounded by kMaxMessageBytes.
//
// Units & frames: receive timestamps in nanoseconds.
#ifndef ODOCAL_BAG_SQLITE_READER_H_
#define ODOCAL_BAG_SQLITE_READER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "odocal/bag/bag_reader.h"

struct sqlite3;

namespace odocal::bag {

class SqliteReader : public BagReader {
 public:
  // 'name' is the file named in errors (the .db3.zstd a temporary .db3 was
  // decompressed from); 'zstd_messages' for compression_mode: message.
  static std::unique_ptr<SqliteReader> Open(const std::filesystem::path& path,
                                            const std::string& name,
                                            bool zstd_messages,
                                            std::string* error);
  ~SqliteReader() override;

  BagFormat format() const override { return BagFormat::kRos2Sqlite; }
  const std::vector<Connection>& connections() const override {
    return connections_;
  }
  bool ReadMessages(const std::function<bool(const Message&)>& visit,
                    std::string* error) override;

 private:
  SqliteReader() = default;
  bool ReadTopics(std::string* error);
  bool HasTable(const char* table, bool* has, std::string* error);
  // Refuses a generated or hidden column in 'table'.
  bool CheckLayout(const char* table, std::string* error);
  // SQLite's progress callback: interrupts a query past max_steps_.
  static int OnProgress(void* reader);
  std::string SqliteError(const std::string& what) const;

  sqlite3* db_ = nullptr;
  std::string name_;
  bool zstd_messages_ = false;
  uint64_t steps_ = 0;
  uint64_t max_steps_ = 0;
  std::vector<Connection> connections_;
  std::vector<uint8_t> buffer_;
};

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_SQLITE_READER_H_
