#include "odocal/bag/mcap_reader.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/crc32.h"
#include "odocal/bag/decompress.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint8_t kOpHeader = 0x01;
constexpr uint8_t kOpFooter = 0x02;
constexpr uint8_t kOpSchema = 0x03;
constexpr uint8_t kOpChannel = 0x04;
constexpr uint8_t kOpMessage = 0x05;
constexpr uint8_t kOpChunk = 0x06;
constexpr uint8_t kOpDataEnd = 0x0F;
// Opcode (1) and content length (8).
constexpr uint64_t kRecordHeaderBytes = 9;
// Footer content: summary_start, summary_offset_start (u64), summary_crc.
constexpr uint64_t kFooterContentBytes = 20;
constexpr uint64_t kFooterRecordBytes =
    kRecordHeaderBytes + kFooterContentBytes;
// Chunk content besides its records: three u64, one u32, the compression
// string (u32 length and at most this many bytes) and the records' u64
// length.
constexpr uint64_t kChunkOverheadBytes = 8 * 3 + 4 + 4 + 256 + 8;
// Message content before the payload: channel id, sequence, two times.
constexpr uint64_t kMessagePrefixBytes = 2 + 4 + 8 + 8;
// Records that are read only for the data section CRC are read in blocks.
constexpr uint64_t kSkipBlockBytes = uint64_t{1} << 20;

// Whether a record of 'length' content bytes at 'offset' (its header
// included) ends at or before 'end'. A header that starts less than its own
// size before 'end' does not fit either (end - offset - kRecordHeaderBytes
// would wrap around and let any length through).
bool RecordFits(uint64_t offset, uint64_t length, uint64_t end) {
  return offset <= end && end - offset >= kRecordHeaderBytes &&
         length <= end - offset - kRecordHeaderBytes;
}

bool ParseCodec(std::string_view name, Codec* codec) {
  if (name.empty()) {
    *codec = Codec::kNone;
  } else if (name == "lz4") {
    *codec = Codec::kLz4Frame;
  } else if (name == "zstd") {
    *codec = Codec::kZstd;
  } else {
    return false;
  }
  return true;
}

}  // namespace

std::string McapReader::Where(uint64_t offset) const {
  return file_.name() + ": offset " + std::to_string(offset) + ": ";
}

std::unique_ptr<McapReader> McapReader::Open(const std::filesystem::path& path,
                                             std::string* error) {
  std::unique_ptr<McapReader> reader(new McapReader());
  BagFile& file = reader->file_;
  if (!file.Open(path, error)) return nullptr;
  uint8_t magic[8] = {};
  if (!file.ReadAt(0, 8, magic) || std::memcmp(magic, kMagic, 8) != 0) {
    Fail(error, file.name() + ": not an MCAP file (no MCAP magic)");
    return nullptr;
  }
  uint8_t opcode = 0;
  if (!file.ReadAt(8, 1, &opcode) || opcode != kOpHeader) {
    Fail(error, file.name() + ": no MCAP Header record after the magic");
    return nullptr;
  }
  const uint64_t size = file.size();
  if (size < 8 + kFooterRecordBytes + 8 || !file.ReadAt(size - 8, 8, magic) ||
      std::memcmp(magic, kMagic, 8) != 0) {
    Fail(error,
         file.name() +
             ": truncated: the file does not end with the MCAP "
             "footer and magic (the recording did not finish?)");
    return nullptr;
  }
  const uint64_t footer_offset = size - 8 - kFooterRecordBytes;
  std::vector<uint8_t> footer;
  file.ReadAt(footer_offset, kFooterRecordBytes, &footer);
  ByteCursor cursor(footer.data(), footer.size());
  uint64_t length = 0;
  uint64_t summary_start = 0;
  cursor.ReadU8(&opcode);
  cursor.ReadU64(&length);
  cursor.ReadU64(&summary_start);
  if (opcode != kOpFooter || length != kFooterContentBytes ||
      summary_start > footer_offset) {
    Fail(error, reader->Where(footer_offset) + "corrupt MCAP Footer record");
    return nullptr;
  }
  reader->data_end_ = summary_start != 0 ? summary_start : footer_offset;
  bool has_channels = false;
  if (summary_start != 0 && !reader->ReadSummary(&has_channels, error)) {
    return nullptr;
  }
  if (!has_channels) {
    // No summary to list the channels: collect them from the data section.
    bool stopped = false;
    std::string scan_error;
    const RecordVisitor collect = [&](uint8_t op, ByteCursor* content) {
      if (op != kOpSchema && op != kOpChannel) return true;
      return reader->ReadSchemaOrChannel(op, content, &scan_error);
    };
    if (!reader->ScanDataSection(collect, &stopped, &scan_error) || stopped) {
      Fail(error, scan_error);
      return nullptr;
    }
  }
  return reader;
}

bool McapReader::ReadSummary(bool* has_channels, std::string* error) {
  const uint64_t footer_offset = file_.size() - 8 - kFooterRecordBytes;
  std::vector<uint8_t> header(kRecordHeaderBytes);
  std::vector<uint8_t> content;
  uint64_t offset = data_end_;
  while (offset < footer_offset) {
    uint8_t opcode = 0;
    uint64_t length = 0;
    ByteCursor cursor(header.data(), header.size());
    if (!file_.ReadAt(offset, kRecordHeaderBytes, header.data()) ||
        !cursor.ReadU8(&opcode) || !cursor.ReadU64(&length) ||
        !RecordFits(offset, length, footer_offset)) {
      return Fail(error, Where(offset) + "truncated summary record");
    }
    if (opcode == kOpSchema || opcode == kOpChannel) {
      if (length > kMaxRecordBytes) {
        return Fail(error,
                    Where(offset) + "summary record of " +
                        std::to_string(length) + " bytes, more than " +
                        std::to_string(kMaxRecordBytes));
      }
      file_.ReadAt(offset + kRecordHeaderBytes, length, &content);
      ByteCursor record(content.data(), content.size());
      std::string record_error;
      if (!ReadSchemaOrChannel(opcode, &record, &record_error)) {
        return Fail(error, Where(offset) + record_error);
      }
      *has_channels |= opcode == kOpChannel;
    }
    offset += kRecordHeaderBytes + length;
  }
  return true;
}

bool McapReader::ReadSchemaOrChannel(uint8_t opcode,
                                     ByteCursor* content,
                                     std::string* error) {
  uint16_t id = 0;
  if (opcode == kOpSchema) {
    Connection schema;
    std::string_view data;
    if (!content->ReadU16(&id) || !content->ReadPrefixed32(&schema.type) ||
        !content->ReadPrefixed32(&schema.schema_encoding) ||
        !content->ReadPrefixed32(&data)) {
      return Fail(error, file_.name() + ": truncated MCAP Schema record");
    }
    schema.schema.assign(data);
    schemas_[id] = std::move(schema);
    return true;
  }
  uint16_t schema_id = 0;
  Connection channel;
  if (!content->ReadU16(&id) || !content->ReadU16(&schema_id) ||
      !content->ReadPrefixed32(&channel.topic) ||
      !content->ReadPrefixed32(&channel.message_encoding)) {
    return Fail(error, file_.name() + ": truncated MCAP Channel record");
  }
  if (channel_index_.count(id) != 0) return true;  // Repeated in a summary.
  if (schema_id != 0) {
    const auto schema = schemas_.find(schema_id);
    if (schema == schemas_.end()) {
      return Fail(error,
                  file_.name() + ": channel " + std::to_string(id) + " (" +
                      channel.topic + ") names schema " +
                      std::to_string(schema_id) +
                      ", which the file does not define");
    }
    channel.type = schema->second.type;
    channel.schema_encoding = schema->second.schema_encoding;
    channel.schema = schema->second.schema;
  }
  channel.id = id;
  channel_index_[id] = connections_.size();
  connections_.push_back(std::move(channel));
  return true;
}

bool McapReader::ScanDataSection(const RecordVisitor& visitor,
                                 bool* stopped,
                                 std::string* error) {
  uint32_t crc = Crc32(0, kMagic, 8);
  std::vector<uint8_t> header(kRecordHeaderBytes);
  uint64_t offset = 8;
  while (offset < data_end_) {
    uint8_t opcode = 0;
    uint64_t length = 0;
    ByteCursor cursor(header.data(), header.size());
    if (!file_.ReadAt(offset, kRecordHeaderBytes, header.data()) ||
        !cursor.ReadU8(&opcode) || !cursor.ReadU64(&length) ||
        !RecordFits(offset, length, data_end_)) {
      return Fail(error,
                  Where(offset) + "truncated record (opcode " +
                      std::to_string(opcode) + ", " + std::to_string(length) +
                      " bytes)");
    }
    if (opcode == kOpDataEnd) {
      uint32_t expected_crc = 0;
      std::vector<uint8_t> content;
      file_.ReadAt(
          offset + kRecordHeaderBytes, std::min<uint64_t>(length, 4), &content);
      ByteCursor end(content.data(), content.size());
      if (end.ReadU32(&expected_crc) && expected_crc != 0 &&
          expected_crc != crc) {
        return Fail(error,
                    Where(offset) + "data section CRC mismatch (corrupt file)");
      }
      return true;
    }
    crc = Crc32(crc, header.data(), header.size());
    const uint64_t content_offset = offset + kRecordHeaderBytes;
    const bool wanted = opcode == kOpChunk || opcode == kOpMessage ||
                        opcode == kOpSchema || opcode == kOpChannel;
    if (wanted) {
      const uint64_t limit =
          opcode == kOpChunk     ? kMaxChunkBytes + kChunkOverheadBytes
          : opcode == kOpMessage ? kMaxMessageBytes + kMessagePrefixBytes
                                 : kMaxRecordBytes;
      if (length > limit) {
        return Fail(error,
                    Where(offset) + "record of " + std::to_string(length) +
                        " bytes, more than the limit of " +
                        std::to_string(limit));
      }
      if (!file_.ReadAt(content_offset, length, &chunk_)) {
        return Fail(error, Where(offset) + "read error");
      }
      crc = Crc32(crc, chunk_.data(), chunk_.size());
      ByteCursor content(chunk_.data(), chunk_.size());
      const bool keep_going =
          opcode == kOpChunk
              ? ScanChunk(offset, &content, visitor, stopped, error)
              : visitor(opcode, &content);
      if (!keep_going || *stopped) {
        *stopped = keep_going ? *stopped : error->empty();
        return error->empty();
      }
    } else {
      // Other records (indexes, attachments, metadata): only their CRC.
      std::vector<uint8_t> block;
      for (uint64_t done = 0; done < length; done += block.size()) {
        if (!file_.ReadAt(content_offset + done,
                          std::min(kSkipBlockBytes, length - done),
                          &block)) {
          return Fail(error, Where(offset) + "read error");
        }
        crc = Crc32(crc, block.data(), block.size());
      }
    }
    offset = content_offset + length;
  }
  return true;
}

bool McapReader::ScanChunk(uint64_t offset,
                           ByteCursor* content,
                           const RecordVisitor& visitor,
                           bool* stopped,
                           std::string* error) {
  uint64_t start_ns = 0;
  uint64_t end_ns = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string_view compression;
  uint64_t records_length = 0;
  const uint8_t* records = nullptr;
  if (!content->ReadU64(&start_ns) || !content->ReadU64(&end_ns) ||
      !content->ReadU64(&uncompressed_size) ||
      !content->ReadU32(&uncompressed_crc) ||
      !content->ReadPrefixed32(&compression) ||
      !content->ReadU64(&records_length) ||
      !content->ReadBytes(records_length, &records)) {
    return Fail(error, Where(offset) + "truncated chunk");
  }
  Codec codec = Codec::kNone;
  if (!ParseCodec(compression, &codec)) {
    return Fail(error,
                Where(offset) + "unsupported chunk compression '" +
                    std::string(compression) + "'");
  }
  if (uncompressed_size > kMaxChunkBytes) {
    return Fail(error,
                Where(offset) + "chunk declares " +
                    std::to_string(uncompressed_size) +
                    " uncompressed bytes, more than the limit of " +
                    std::to_string(kMaxChunkBytes) +
                    " (corrupt, or a decompression bomb)");
  }
  const uint8_t* data = records;
  if (codec != Codec::kNone) {
    std::string codec_error;
    if (!DecompressExact(codec,
                         records,
                         records_length,
                         uncompressed_size,
                         &records_,
                         &codec_error)) {
      return Fail(error, Where(offset) + "chunk: " + codec_error);
    }
    data = records_.data();
  } else if (records_length != uncompressed_size) {
    return Fail(error,
                Where(offset) + "uncompressed chunk of " +
                    std::to_string(records_length) + " bytes declares " +
                    std::to_string(uncompressed_size));
  }
  const size_t size = static_cast<size_t>(uncompressed_size);
  if (uncompressed_crc != 0 && Crc32(0, data, size) != uncompressed_crc) {
    return Fail(error, Where(offset) + "chunk CRC mismatch (corrupt chunk)");
  }
  ByteCursor inner(data, size);
  while (inner.remaining() > 0) {
    const size_t record_offset = inner.offset();
    uint8_t opcode = 0;
    uint64_t length = 0;
    const uint8_t* bytes = nullptr;
    if (!inner.ReadU8(&opcode) || !inner.ReadU64(&length) ||
        !inner.ReadBytes(length, &bytes)) {
      return Fail(error,
                  Where(offset) + "truncated record at byte " +
                      std::to_string(record_offset) + " of the chunk");
    }
    ByteCursor record(bytes, static_cast<size_t>(length));
    if (!visitor(opcode, &record)) {
      *stopped = error->empty();
      return error->empty();
    }
  }
  return true;
}

bool McapReader::ReadMessages(const std::function<bool(const Message&)>& visit,
                              std::string* error) {
  std::string scan_error;
  const RecordVisitor on_record = [&](uint8_t opcode, ByteCursor* content) {
    if (opcode != kOpMessage) return true;
    uint16_t channel = 0;
    uint32_t sequence = 0;
    uint64_t log_time = 0;
    uint64_t publish_time = 0;
    if (!content->ReadU16(&channel) || !content->ReadU32(&sequence) ||
        !content->ReadU64(&log_time) || !content->ReadU64(&publish_time)) {
      return Fail(&scan_error, file_.name() + ": truncated MCAP Message");
    }
    if (channel_index_.count(channel) == 0) {
      return Fail(&scan_error,
                  file_.name() + ": message on channel " +
                      std::to_string(channel) +
                      ", which the file does not define");
    }
    if (log_time > uint64_t{kMaxLogTimeNs}) {
      return Fail(&scan_error,
                  file_.name() + ": " + LogTimeBeyondInt64(log_time));
    }
    Message message;
    message.connection_id = channel;
    message.log_time_ns = static_cast<int64_t>(log_time);
    message.data = content->here();
    message.size = content->remaining();
    return visit(message);
  };
  bool stopped = false;
  if (!ScanDataSection(on_record, &stopped, &scan_error)) {
    return Fail(error, scan_error);
  }
  return true;
}

}  // namespace odocal::bag
