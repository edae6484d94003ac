#include "odocal/bag/ros1_reader.h"

#include <cstring>
#include <utility>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/decompress.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr uint64_t kMagicBytes = sizeof(kMagic) - 1;
constexpr uint8_t kOpMessageData = 0x02;
constexpr uint8_t kOpBagHeader = 0x03;
constexpr uint8_t kOpChunk = 0x05;
constexpr uint8_t kOpConnection = 0x07;

// Splits a record header (or a connection record's data, which has the same
// form) into its fields.
bool ParseFields(const uint8_t* data,
                 size_t size,
                 std::map<std::string_view, std::string_view>* fields) {
  fields->clear();
  ByteCursor cursor(data, size);
  while (cursor.remaining() > 0) {
    std::string_view field;
    if (!cursor.ReadPrefixed32(&field)) return false;
    const size_t equals = field.find('=');
    if (equals == std::string_view::npos) return false;
    (*fields)[field.substr(0, equals)] = field.substr(equals + 1);
  }
  return true;
}

template <typename T>
bool FieldAs(const std::map<std::string_view, std::string_view>& fields,
             std::string_view name,
             T* value) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) return false;
  ByteCursor cursor(reinterpret_cast<const uint8_t*>(it->second.data()),
                    sizeof(T));
  if constexpr (sizeof(T) == 1) return cursor.ReadU8(value);
  if constexpr (sizeof(T) == 4) return cursor.ReadU32(value);
  if constexpr (sizeof(T) == 8) return cursor.ReadU64(value);
  return false;
}

// Reads one record "header_len header data_len data" at 'offset' of 'file'
// into the buffers, each length checked against the file and 'max_data'.
bool ReadRecord(const BagFile& file,
                uint64_t offset,
                uint64_t end,
                uint64_t max_data,
                std::vector<uint8_t>* header,
                std::vector<uint8_t>* data,
                uint64_t* next,
                std::string* what) {
  uint8_t length_bytes[4] = {};
  uint32_t header_length = 0;
  uint32_t data_length = 0;
  ByteCursor cursor(length_bytes, 4);
  if (!file.ReadAt(offset, 4, length_bytes) ||
      !cursor.ReadU32(&header_length) || header_length > kMaxRecordBytes ||
      offset + 8 + header_length > end ||
      !file.ReadAt(offset + 4, header_length, header)) {
    *what = "truncated or oversized record header";
    return false;
  }
  ByteCursor data_cursor(length_bytes, 4);
  if (!file.ReadAt(offset + 4 + header_length, 4, length_bytes) ||
      !data_cursor.ReadU32(&data_length)) {
    *what = "truncated record";
    return false;
  }
  const uint64_t data_offset = offset + 8 + header_length;
  if (data_length > end - data_offset) {
    *what = "truncated record (" + std::to_string(data_length) +
            " data bytes declared)";
    return false;
  }
  if (data_length > max_data) {
    *what = "record of " + std::to_string(data_length) +
            " bytes, more than the limit of " + std::to_string(max_data);
    return false;
  }
  if (data != nullptr && !file.ReadAt(data_offset, data_length, data)) {
    *what = "read error";
    return false;
  }
  *next = data_offset + data_length;
  return true;
}

}  // namespace

std::string Ros1Reader::Where(uint64_t offset) const {
  return file_.name() + ": offset " + std::to_string(offset) + ": ";
}

std::unique_ptr<Ros1Reader> Ros1Reader::Open(const std::filesystem::path& path,
                                             std::string* error) {
  std::unique_ptr<Ros1Reader> reader(new Ros1Reader());
  if (!reader->file_.Open(path, error)) return nullptr;
  const BagFile& file = reader->file_;
  char magic[kMagicBytes] = {};
  if (!file.ReadAt(0, kMagicBytes, reinterpret_cast<uint8_t*>(magic)) ||
      std::memcmp(magic, kMagic, kMagicBytes) != 0) {
    Fail(error, file.name() + ": not a ROS 1 bag v2.0 (no #ROSBAG V2.0)");
    return nullptr;
  }
  std::string what;
  Fields fields;
  uint8_t op = 0;
  if (!ReadRecord(file,
                  kMagicBytes,
                  file.size(),
                  kMaxRecordBytes,
                  &reader->header_,
                  nullptr,
                  &reader->data_start_,
                  &what) ||
      !ParseFields(reader->header_.data(), reader->header_.size(), &fields) ||
      !FieldAs(fields, "op", &op) || op != kOpBagHeader ||
      !FieldAs(fields, "index_pos", &reader->index_pos_)) {
    Fail(error,
         reader->Where(kMagicBytes) + "corrupt bag header record" +
             (what.empty() ? "" : ": " + what));
    return nullptr;
  }
  if (reader->index_pos_ >= file.size()) {
    Fail(error,
         file.name() + ": truncated: the index is at offset " +
             std::to_string(reader->index_pos_) + ", beyond the " +
             std::to_string(file.size()) + " bytes of the file");
    return nullptr;
  }
  if (reader->index_pos_ == 0 || reader->index_pos_ < reader->data_start_) {
    Fail(error,
         file.name() + ": the bag is not indexed (index_pos " +
             std::to_string(reader->index_pos_) +
             "; the recording did not finish? `rosbag reindex` "
             "repairs it)");
    return nullptr;
  }
  if (!reader->ReadConnections(error)) return nullptr;
  return reader;
}

bool Ros1Reader::ReadConnections(std::string* error) {
  uint64_t offset = index_pos_;
  Fields fields;
  while (offset < file_.size()) {
    std::string what;
    uint64_t next = 0;
    uint8_t op = 0;
    if (!ReadRecord(file_,
                    offset,
                    file_.size(),
                    kMaxRecordBytes,
                    &header_,
                    &data_,
                    &next,
                    &what)) {
      return Fail(error, Where(offset) + what);
    }
    if (!ParseFields(header_.data(), header_.size(), &fields) ||
        !FieldAs(fields, "op", &op)) {
      return Fail(error, Where(offset) + "corrupt record header");
    }
    if (op == kOpConnection &&
        !ReadConnection(fields, data_.data(), data_.size(), error)) {
      return false;
    }
    offset = next;
  }
  return true;
}

bool Ros1Reader::ReadConnection(const Fields& header,
                                const uint8_t* data,
                                size_t size,
                                std::string* error) {
  uint32_t id = 0;
  Fields fields;
  if (!FieldAs(header, "conn", &id) || header.count("topic") == 0 ||
      !ParseFields(data, size, &fields) || fields.count("type") == 0) {
    return Fail(error, file_.name() + ": corrupt connection record");
  }
  if (connection_index_.count(id) != 0) return true;
  Connection connection;
  connection.id = static_cast<int>(id);
  connection.topic.assign(header.at("topic"));
  connection.type.assign(fields.at("type"));
  connection.message_encoding = "ros1";
  const auto definition = fields.find("message_definition");
  if (definition != fields.end()) {
    connection.schema_encoding = "ros1msg";
    connection.schema.assign(definition->second);
  }
  connection_index_[id] = connections_.size();
  connections_.push_back(std::move(connection));
  return true;
}

bool Ros1Reader::ReadMessages(const std::function<bool(const Message&)>& visit,
                              std::string* error) {
  uint64_t offset = data_start_;
  Fields fields;
  while (offset < index_pos_) {
    std::string what;
    uint64_t next = 0;
    if (!ReadRecord(file_,
                    offset,
                    index_pos_,
                    kMaxChunkBytes,
                    &header_,
                    &data_,
                    &next,
                    &what)) {
      return Fail(error, Where(offset) + what);
    }
    uint8_t op = 0;
    if (!ParseFields(header_.data(), header_.size(), &fields) ||
        !FieldAs(fields, "op", &op)) {
      return Fail(error, Where(offset) + "corrupt record header");
    }
    bool stopped = false;
    if (op == kOpChunk) {
      if (!ScanChunk(offset, fields, visit, &stopped, error)) return false;
    } else if (op == kOpMessageData) {
      if (!VisitMessage(
              fields, data_.data(), data_.size(), visit, &stopped, error)) {
        return false;
      }
    }
    if (stopped) return true;
    offset = next;
  }
  return true;
}

bool Ros1Reader::ScanChunk(uint64_t offset,
                           const Fields& header,
                           const std::function<bool(const Message&)>& visit,
                           bool* stopped,
                           std::string* error) {
  uint32_t size = 0;
  const auto compression = header.find("compression");
  if (compression == header.end() || !FieldAs(header, "size", &size)) {
    return Fail(error, Where(offset) + "corrupt chunk header");
  }
  Codec codec = Codec::kNone;
  if (compression->second == "bz2") {
    codec = Codec::kBz2;
  } else if (compression->second == "lz4") {
    codec = Codec::kLz4Frame;
  } else if (compression->second != "none") {
    return Fail(error,
                Where(offset) + "unsupported chunk compression '" +
                    std::string(compression->second) + "'");
  }
  if (size > kMaxChunkBytes) {
    return Fail(error,
                Where(offset) + "chunk declares " + std::to_string(size) +
                    " uncompressed bytes, more than the limit of " +
                    std::to_string(kMaxChunkBytes) +
                    " (corrupt, or a decompression bomb)");
  }
  std::string codec_error;
  if (!DecompressExact(
          codec, data_.data(), data_.size(), size, &records_, &codec_error)) {
    return Fail(error, Where(offset) + "chunk: " + codec_error);
  }
  ByteCursor cursor(records_.data(), records_.size());
  Fields fields;
  while (cursor.remaining() > 0) {
    const size_t record_offset = cursor.offset();
    std::string_view record_header;
    std::string_view record_data;
    uint8_t op = 0;
    if (!cursor.ReadPrefixed32(&record_header) ||
        !cursor.ReadPrefixed32(&record_data) ||
        !ParseFields(reinterpret_cast<const uint8_t*>(record_header.data()),
                     record_header.size(),
                     &fields) ||
        !FieldAs(fields, "op", &op)) {
      return Fail(error,
                  Where(offset) +
                      "truncated or corrupt record at "
                      "byte " +
                      std::to_string(record_offset) + " of the chunk");
    }
    if (op != kOpMessageData) continue;
    if (!VisitMessage(fields,
                      reinterpret_cast<const uint8_t*>(record_data.data()),
                      record_data.size(),
                      visit,
                      stopped,
                      error)) {
      return false;
    }
    if (*stopped) return true;
  }
  return true;
}

bool Ros1Reader::VisitMessage(const Fields& header,
                              const uint8_t* data,
                              size_t size,
                              const std::function<bool(const Message&)>& visit,
                              bool* stopped,
                              std::string* error) {
  uint32_t id = 0;
  uint64_t time = 0;
  if (!FieldAs(header, "conn", &id) || !FieldAs(header, "time", &time)) {
    return Fail(error, file_.name() + ": corrupt message data record");
  }
  if (connection_index_.count(id) == 0) {
    return Fail(error,
                file_.name() + ": message on connection " + std::to_string(id) +
                    ", which the bag does not define");
  }
  // ROS 1 time: secs (low 32 bits) then nsecs (high 32 bits).
  const int64_t secs = static_cast<int64_t>(time & 0xFFFFFFFFu);
  const int64_t nsecs = static_cast<int64_t>(time >> 32);
  Message message;
  message.connection_id = static_cast<int>(id);
  message.log_time_ns = secs * 1000000000 + nsecs;
  message.data = data;
  message.size = size;
  *stopped = !visit(message);
  return true;
}

}  // namespace odocal::bag
