#include "odocal/bag/sqlite_reader.h"

#include <sqlite3.h>
#include <unistd.h>

#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/decompress.h"
#include "odocal/files.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

// The work bound of SqliteReader::OnProgress: at least kMinSteps virtual
// machine steps, kMaxStepsPerByte more per byte of the file, checked every
// kStepsPerCheck steps. Reading a rosbag2 file sorted by timestamp takes
// about 1 step per byte (a row of 100 bytes is about 50 steps plus its
// share of the sort); 10 000 per byte leave four orders of magnitude.
constexpr uint64_t kMinSteps = uint64_t{1} << 27;
constexpr uint64_t kMaxStepsPerByte = 10000;
constexpr int kStepsPerCheck = 1000;

struct StatementDeleter {
  void operator()(sqlite3_stmt* statement) const {
    sqlite3_finalize(statement);
  }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

std::string ColumnText(sqlite3_stmt* statement, int column) {
  const unsigned char* text = sqlite3_column_text(statement, column);
  return text == nullptr ? std::string()
                         : std::string(reinterpret_cast<const char*>(text));
}

struct Definition {
  std::string encoding;
  std::string text;
};

}  // namespace

SqliteReader::~SqliteReader() {
  if (db_ != nullptr) sqlite3_close(db_);
}

std::string SqliteReader::SqliteError(const std::string& what) const {
  return name_ + ": " + what + ": " + sqlite3_errmsg(db_);
}

std::unique_ptr<SqliteReader> SqliteReader::Open(
    const std::filesystem::path& path,
    const std::string& name,
    bool zstd_messages,
    std::string* error) {
  // util's open first: a FIFO or a device is refused before SQLite would
  // block on it or read it without end.
  InputFile file;
  if (!OpenInputFile(path.string(),
                     std::numeric_limits<uint64_t>::max(),
                     /*directory_allowed=*/false,
                     &file,
                     error)) {
    return nullptr;
  }
  ::close(file.fd);
  std::unique_ptr<SqliteReader> reader(new SqliteReader());
  reader->name_ = name;
  reader->zstd_messages_ = zstd_messages;
  if (sqlite3_open_v2(path.c_str(),
                      &reader->db_,
                      SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    Fail(error, reader->SqliteError("cannot open"));
    return nullptr;
  }
  // No value read may be larger than a message (a definition is smaller):
  // SQLite refuses to make one ("string or blob too big").
  sqlite3_limit(reader->db_, SQLITE_LIMIT_LENGTH, kMaxMessageBytes);
  // The work a query may take is bounded by the file's size: a rosbag2
  // file is read in well under kMaxStepsPerByte virtual machine steps per
  // byte, so a file whose reading takes more is refused, not run for
  // minutes.
  reader->max_steps_ = kMinSteps + kMaxStepsPerByte * file.size_bytes;
  sqlite3_progress_handler(
      reader->db_, kStepsPerCheck, &SqliteReader::OnProgress, reader.get());
  if (!reader->CheckLayout("topics", error) ||
      !reader->CheckLayout("messages", error) || !reader->ReadTopics(error)) {
    return nullptr;
  }
  return reader;
}

int SqliteReader::OnProgress(void* reader) {
  SqliteReader* self = static_cast<SqliteReader*>(reader);
  self->steps_ += kStepsPerCheck;
  return self->steps_ > self->max_steps_ ? 1 : 0;  // Non-zero interrupts.
}

bool SqliteReader::CheckLayout(const char* table, std::string* error) {
  // rosbag2 stores every column: a generated column (computed when read,
  // e.g. a zeroblob of 60 MB per row) or a virtual table is no recording,
  // and reading it could take any time and memory.
  sqlite3_stmt* raw = nullptr;
  const std::string sql =
      std::string("SELECT name, hidden FROM pragma_table_xinfo('") + table +
      "')";
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    return Fail(error, SqliteError("not a rosbag2 sqlite3 file"));
  }
  Statement statement(raw);
  int status = SQLITE_ROW;
  while ((status = sqlite3_step(raw)) == SQLITE_ROW) {
    const int hidden = sqlite3_column_int(raw, 1);
    if (hidden != 0) {
      return Fail(
          error,
          name_ + ": column " + table + "." + ColumnText(raw, 0) +
              (hidden == 1 ? " is hidden (a virtual table)" : " is generated") +
              ": not a rosbag2 sqlite3 file (rosbag2 stores every "
              "column)");
    }
  }
  if (status != SQLITE_DONE) {
    return Fail(error, SqliteError("not a rosbag2 sqlite3 file"));
  }
  return true;
}

bool SqliteReader::HasTable(const char* table, bool* has, std::string* error) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT 1 FROM sqlite_master WHERE type='table' AND "
                         "name=?",
                         -1,
                         &raw,
                         nullptr) != SQLITE_OK) {
    return Fail(error, SqliteError("not a rosbag2 sqlite3 file"));
  }
  Statement statement(raw);
  sqlite3_bind_text(raw, 1, table, -1, SQLITE_STATIC);
  const int status = sqlite3_step(raw);
  if (status != SQLITE_ROW && status != SQLITE_DONE) {
    return Fail(error, SqliteError("not a rosbag2 sqlite3 file"));
  }
  *has = status == SQLITE_ROW;
  return true;
}

bool SqliteReader::ReadTopics(std::string* error) {
  bool has_topics = false;
  bool has_messages = false;
  bool has_definitions = false;
  if (!HasTable("topics", &has_topics, error) ||
      !HasTable("messages", &has_messages, error) ||
      !HasTable("message_definitions", &has_definitions, error)) {
    return false;
  }
  if (!has_topics || !has_messages) {
    return Fail(error,
                name_ +
                    ": not a rosbag2 sqlite3 file (no 'topics' and "
                    "'messages' tables)");
  }
  std::map<std::string, Definition> definitions;
  sqlite3_stmt* raw = nullptr;
  if (has_definitions) {
    if (sqlite3_prepare_v2(db_,
                           "SELECT topic_type, encoding, "
                           "encoded_message_definition FROM "
                           "message_definitions",
                           -1,
                           &raw,
                           nullptr) != SQLITE_OK) {
      return Fail(error, SqliteError("corrupt message_definitions table"));
    }
    Statement statement(raw);
    while (sqlite3_step(raw) == SQLITE_ROW) {
      definitions[ColumnText(raw, 0)] = {ColumnText(raw, 1),
                                         ColumnText(raw, 2)};
    }
  }
  if (sqlite3_prepare_v2(db_,
                         "SELECT id, name, type, serialization_format FROM "
                         "topics ORDER BY id",
                         -1,
                         &raw,
                         nullptr) != SQLITE_OK) {
    return Fail(error, SqliteError("corrupt topics table"));
  }
  Statement statement(raw);
  int status = SQLITE_ROW;
  while ((status = sqlite3_step(raw)) == SQLITE_ROW) {
    Connection connection;
    connection.id = sqlite3_column_int(raw, 0);
    connection.topic = ColumnText(raw, 1);
    connection.type = ColumnText(raw, 2);
    connection.message_encoding = ColumnText(raw, 3);
    const auto definition = definitions.find(connection.type);
    // rosbag2 stores encoding "unknown" and no text for types whose
    // definition it could not find.
    if (definition != definitions.end() && !definition->second.text.empty()) {
      connection.schema_encoding = definition->second.encoding;
      connection.schema = definition->second.text;
    }
    connections_.push_back(std::move(connection));
  }
  if (status != SQLITE_DONE) {
    return Fail(error, SqliteError("cannot read the topics table"));
  }
  return true;
}

bool SqliteReader::ReadMessages(
    const std::function<bool(const Message&)>& visit, std::string* error) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT topic_id, timestamp, data FROM messages "
                         "ORDER BY timestamp, id",
                         -1,
                         &raw,
                         nullptr) != SQLITE_OK) {
    return Fail(error, SqliteError("corrupt messages table"));
  }
  Statement statement(raw);
  int status = SQLITE_ROW;
  int64_t row = 0;
  while ((status = sqlite3_step(raw)) == SQLITE_ROW) {
    ++row;
    Message message;
    message.connection_id = sqlite3_column_int(raw, 0);
    message.log_time_ns = sqlite3_column_int64(raw, 1);
    if (message.log_time_ns < 0) {
      return Fail(error,
                  name_ + ": message " + std::to_string(row) + ": log time " +
                      std::to_string(message.log_time_ns) +
                      " ns is before 1970 (not a receive time)");
    }
    message.data = static_cast<const uint8_t*>(sqlite3_column_blob(raw, 2));
    message.size = static_cast<size_t>(sqlite3_column_bytes(raw, 2));
    if (message.size > kMaxMessageBytes) {
      return Fail(error,
                  name_ + ": message " + std::to_string(row) + " of " +
                      std::to_string(message.size) +
                      " bytes, more than the limit of " +
                      std::to_string(kMaxMessageBytes));
    }
    if (zstd_messages_) {
      std::string codec_error;
      if (!DecompressZstdBounded(message.data,
                                 message.size,
                                 kMaxMessageBytes,
                                 &buffer_,
                                 &codec_error)) {
        return Fail(error,
                    name_ + ": message " + std::to_string(row) +
                        " (compression_mode: message): " + codec_error);
      }
      message.data = buffer_.data();
      message.size = buffer_.size();
    }
    if (!visit(message)) return true;
  }
  if (status == SQLITE_INTERRUPT) {
    return Fail(error,
                name_ + ": reading the messages table takes more than " +
                    std::to_string(max_steps_) + " SQLite steps, " +
                    std::to_string(kMaxStepsPerByte) +
                    " per byte of the file: not a rosbag2 recording");
  }
  if (status != SQLITE_DONE) {
    return Fail(error, SqliteError("cannot read the messages table"));
  }
  return true;
}

}  // namespace odocal::bag
