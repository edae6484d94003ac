#include "odocal/io/csv_scan.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>

namespace odocal::internal {
namespace {

// The block in which files are read.
constexpr size_t kBlockBytes = size_t{1} << 20;

std::string Location(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

std::string_view Trim(std::string_view text) {
  size_t begin = 0;
  size_t end = text.size();
  while (begin < end && (text[begin] == ' ' || text[begin] == '\t')) ++begin;
  while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
  return text.substr(begin, end - begin);
}

// The separator a line uses instead of commas ("tabs", "semicolons"), or null:
// a line without commas that splits on tabs or semicolons into several fields.
const char* ForeignSeparator(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return nullptr;
  const std::string_view trimmed = Trim(line);
  if (trimmed.find('\t') != std::string_view::npos) return "tabs";
  if (trimmed.find(';') != std::string_view::npos) return "semicolons";
  return nullptr;
}

// "<file>:<line>: <column>: missing ..." or "... extra field ..." for a row
// of 'num_fields' fields where 'num_columns' were expected.
std::string RaggedRowError(const std::string& file,
                           int line_number,
                           size_t num_fields,
                           size_t num_columns,
                           const std::vector<std::string>& names) {
  if (num_fields < num_columns) {
    const std::string name = num_fields < names.size()
                                 ? names[num_fields]
                                 : "column " + std::to_string(num_fields + 1);
    return Location(file, line_number) + name + ": missing (row has " +
           std::to_string(num_fields) + " fields, expected " +
           std::to_string(num_columns) + ")";
  }
  return Location(file, line_number) + "column " +
         std::to_string(num_columns + 1) + ": extra field (row has " +
         std::to_string(num_fields) + " fields, expected " +
         std::to_string(num_columns) + ")";
}

// What a byte is to SplitAndCheck: a separator, a control character (other
// than tab) or DEL that no text CSV holds, or anything else.
enum class ByteClass : unsigned char { kPlain, kComma, kControl };

constexpr std::array<ByteClass, 256> MakeByteClasses() {
  std::array<ByteClass, 256> classes{};
  for (int c = 0; c < 0x20; ++c) {
    classes[c] = c == '\t' ? ByteClass::kPlain : ByteClass::kControl;
  }
  classes[0x7f] = ByteClass::kControl;
  classes[','] = ByteClass::kComma;
  return classes;
}
constexpr std::array<ByteClass, 256> kByteClasses = MakeByteClasses();

// Whether 'text' holds a byte that SplitAndCheck looks at one by one: a
// control character other than tab and LF, or DEL. Branch-free, so that the
// compiler can vectorise it.
bool HasControlByte(std::string_view text) {
  // Byte-wide lanes: 16 or 32 bytes per vector step.
  uint8_t found = 0;
  for (const char byte : text) {
    const uint8_t c = static_cast<uint8_t>(byte);
    const bool control = (c < 0x20) & (c != '\t') & (c != '\n');
    found |= static_cast<uint8_t>(control | (c == 0x7f));
  }
  return found != 0;
}

// The number of "\n" in 'text': byte-wide counts over blocks of 255 bytes,
// which the compiler vectorises (std::count compares one byte at a time).
size_t CountNewlines(std::string_view text) {
  size_t count = 0;
  const char* p = text.data();
  size_t left = text.size();
  while (left > 0) {
    const size_t block = std::min<size_t>(left, 255);
    uint8_t in_block = 0;
    for (size_t i = 0; i < block; ++i) in_block += p[i] == '\n' ? 1 : 0;
    count += in_block;
    p += block;
    left -= block;
  }
  return count;
}

// The scan of one file, line by line. Errors are kept by precedence: kText
// (binary data, CR alone: checked over the whole file first) over kStructure
// (the first line, blank lines, ragged rows: checked over all lines next) over
// kVisitor (what the visitor refuses, row by row last).
class Scanner {
 public:
  Scanner(const std::string& file,
          const CsvOptions& options,
          CsvVisitor* visitor,
          size_t max_rows)
      : options_(options), visitor_(visitor), max_rows_(max_rows) {
    table_.file = file;
    table_.show_excerpts = options.show_excerpts;
    num_columns_ = static_cast<size_t>(options.expected_columns);
    names_ = options.column_names;
  }

  // Handles the complete lines of 'window' (and, when 'at_eof', the last
  // one without its "\n"); returns the bytes handled. After a text error it
  // handles nothing more.
  size_t Feed(std::string_view window, bool at_eof) {
    // The complete lines end at the window's last "\n" (found once per
    // window): a run of them may go to the visitor at once.
    size_t lines_end = 0;
    if (takes_lines_) {
      lines_end = window.size();
      while (lines_end > 0 && window[lines_end - 1] != '\n') --lines_end;
    }
    // Whether the rest of the window holds a control byte is looked at once
    // a second line of it goes the usual way (the first, often the header,
    // is looked at alone): the lines that go to the visitor at once are
    // never looked at twice.
    int usual_lines = 0;
    // Not after a CR LF line end: the visitor takes no such line, and the
    // other lines of the window most likely end so too.
    bool offer_runs = true;
    size_t start = 0;
    while (start < window.size() && level_ != Level::kText) {
      if (start < lines_end && offer_runs && takes_lines_ && OffersLines()) {
        start += FeedLines(window.substr(start, lines_end - start));
        if (start == window.size()) break;
      }
      const void* found =
          std::memchr(window.data() + start, '\n', window.size() - start);
      if (found == nullptr && !at_eof) break;
      const size_t end = found == nullptr
                             ? window.size()
                             : static_cast<const char*>(found) - window.data();
      std::string_view line = window.substr(start, end - start);
      // CR LF: the CR belongs to the line end.
      if (found != nullptr && !line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
        offer_runs = false;
      }
      ++line_number_;
      // A line without a control byte (most files) is split at its commas
      // with memchr; one with any (CR LF ends, binary data) byte by byte.
      if (usual_lines == 0) {
        clean_ = !HasControlByte(line);
      } else if (usual_lines == 1) {
        clean_ = !HasControlByte(window.substr(start));
      }
      ++usual_lines;
      HandleLine(line);
      start = found == nullptr ? window.size() : end + 1;
    }
    return start;
  }

  // The outcome after the last Feed: 'total_bytes' is the size of the text.
  bool Finish(uint64_t total_bytes, std::string* error) {
    if (total_bytes == 0) {
      *error = Location(table_.file, 1) + "file is empty";
      return false;
    }
    if (level_ != Level::kNone) {
      *error = std::move(error_);
      return false;
    }
    if (!started_) {
      *error = Location(table_.file, 1) + "file is blank";
      return false;
    }
    return visitor_->OnEnd(table_, error);
  }

 private:
  enum class Level { kNone, kVisitor, kStructure, kText };

  // Keeps 'message' unless an error of the same or a higher level is kept.
  void Keep(Level level, std::string message) {
    if (level <= level_) return;
    level_ = level;
    error_ = std::move(message);
  }

  // Splits 'line' into trimmed fields and checks its bytes; false after a
  // text error.
  bool SplitAndCheck(std::string_view line) {
    fields_.clear();
    if (clean_) {
      const char* const end = line.data() + line.size();
      const char* field = line.data();
      for (;;) {
        const void* comma = std::memchr(field, ',', end - field);
        if (comma == nullptr) break;
        const char* const field_end = static_cast<const char*>(comma);
        fields_.push_back(Trim(std::string_view(field, field_end - field)));
        field = field_end + 1;
      }
      fields_.push_back(Trim(std::string_view(field, end - field)));
      return true;
    }
    size_t field_start = 0;
    for (size_t i = 0; i < line.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(line[i]);
      // One table look-up per byte: most bytes are neither.
      const ByteClass byte_class = kByteClasses[c];
      if (byte_class == ByteClass::kPlain) continue;
      if (byte_class == ByteClass::kComma) {
        fields_.push_back(Trim(line.substr(field_start, i - field_start)));
        field_start = i + 1;
      } else {
        Keep(Level::kText, TextError(c, i));
        return false;
      }
    }
    fields_.push_back(Trim(line.substr(field_start)));
    return true;
  }

  std::string TextError(unsigned char c, size_t index) const {
    const std::string where = Location(table_.file, line_number_) + "byte " +
                              std::to_string(index + 1) + ": ";
    if (c == '\r') {
      return where +
             "a line ends in CR alone (classic Mac line ends); odocal "
             "reads lines ended by LF or CR LF";
    }
    char byte[8];
    std::snprintf(byte, sizeof(byte), "0x%02x", c);
    return where + "binary data (" + byte + "), expected a text CSV";
  }

  // Whether a non-empty line goes to the visitor's OnLine first.
  bool OffersLines() const {
    return started_ && level_ == Level::kNone && first_blank_line_ == 0;
  }

  // Hands the leading complete lines of 'lines' (each ended by "\n") to
  // the visitor's OnLines; returns the bytes it took.
  size_t FeedLines(std::string_view lines) {
    int num_lines = 0;
    const size_t taken =
        visitor_->OnLines(table_, line_number_ + 1, lines, &num_lines);
    if (taken == CsvVisitor::kNoLines) {
      takes_lines_ = false;
      return 0;
    }
    line_number_ += num_lines;
    return taken;
  }

  void HandleLine(std::string_view line) {
    if (OffersLines() && !line.empty()) {
      std::string message;
      switch (visitor_->OnLine(table_, line_number_, line, &message)) {
        case CsvVisitor::LineOutcome::kAccepted:
          return;
        case CsvVisitor::LineOutcome::kRefused:
          Keep(Level::kVisitor, std::move(message));
          return;
        case CsvVisitor::LineOutcome::kNotHandled:
          break;
      }
    }
    if (!SplitAndCheck(line)) return;
    if (level_ >= Level::kStructure) return;  // Only text errors matter now.
    const std::string_view trimmed = Trim(line);
    if (options_.skip_comments_and_blank_lines &&
        (trimmed.empty() || trimmed[0] == '#')) {
      return;
    }
    // A blank line counts only when a non-blank one follows it (trailing
    // blank lines are dropped).
    if (trimmed.empty()) {
      if (first_blank_line_ == 0) first_blank_line_ = line_number_;
      return;
    }
    if (first_blank_line_ != 0) {
      HandleBlankLine();
      return;
    }
    if (!started_) {
      started_ = true;
      if (!HandleFirstLine(line, trimmed)) return;
      if (options_.has_header) return;
    }
    HandleRow();
  }

  // The first blank line, followed by a non-blank one: an error.
  void HandleBlankLine() {
    const bool before_header = !started_ && options_.has_header &&
                               !options_.skip_comments_and_blank_lines;
    Keep(Level::kStructure,
         Location(table_.file, first_blank_line_) +
             (before_header ? "blank line before the header (the header "
                              "must be the first line)"
                            : "blank line between rows"));
  }

  // The header, or the first row without one: refuses a comment line before
  // the header and tabs or semicolons as separators.
  bool HandleFirstLine(std::string_view line, std::string_view trimmed) {
    const std::string where = Location(table_.file, line_number_);
    if (options_.has_header && !options_.skip_comments_and_blank_lines &&
        trimmed[0] == '#') {
      Keep(Level::kStructure,
           where +
               "comment line before the header (the header must be the "
               "first line; odocal CSVs have no comments)");
      return false;
    }
    const bool wants_columns =
        options_.has_header || options_.expected_columns > 1;
    if (const char* separator = ForeignSeparator(line)) {
      if (wants_columns) {
        Keep(Level::kStructure,
             where + "fields are separated by " + separator +
                 "; odocal reads comma-separated values");
        return false;
      }
    }
    if (options_.has_header) {
      table_.header.assign(fields_.begin(), fields_.end());
      table_.header_line = line_number_;
      num_columns_ = table_.header.size();
      names_ = table_.header;
    }
    std::string message;
    if (!visitor_->OnHeader(table_, max_rows_, &message)) {
      Keep(Level::kVisitor, std::move(message));
    }
    return true;
  }

  void HandleRow() {
    if (num_columns_ > 0 && fields_.size() != num_columns_) {
      Keep(
          Level::kStructure,
          RaggedRowError(
              table_.file, line_number_, fields_.size(), num_columns_, names_));
      return;
    }
    if (level_ != Level::kNone) return;
    std::string message;
    if (!visitor_->OnRow(table_, line_number_, fields_, &message)) {
      Keep(Level::kVisitor, std::move(message));
    }
  }

  const CsvOptions& options_;
  CsvVisitor* const visitor_;
  const size_t max_rows_;
  CsvTable table_;  // File, header and its line; never rows.
  size_t num_columns_ = 0;
  std::vector<std::string> names_;  // Column names for ragged-row messages.
  std::vector<std::string_view> fields_;
  int line_number_ = 0;
  bool clean_ = false;        // The line being handled has no control byte.
  bool takes_lines_ = true;   // The visitor has not answered kNoLines.
  int first_blank_line_ = 0;  // 0: no blank line waiting.
  bool started_ = false;      // The first non-blank line was handled.
  Level level_ = Level::kNone;
  std::string error_;
};

bool HasUtf8Bom(std::string_view content) {
  return content.substr(0, 3) == "\xef\xbb\xbf";
}

// Reads 'file' to its end in blocks into '*buffer' and hands them to
// 'scanner'; 'total_bytes' gets the size of the text (without a BOM).
bool FeedFile(const std::string& path,
              std::FILE* file,
              uint64_t max_bytes,
              Scanner* scanner,
              uint64_t* total_bytes,
              std::string* error) {
  std::unique_ptr<char[]> buffer(new char[kBlockBytes]);
  size_t capacity = kBlockBytes;
  size_t begin = 0;  // Start of the bytes not handled yet.
  size_t filled = 0;
  uint64_t read_bytes = 0;
  bool first_block = true;
  bool bom = false;
  while (true) {
    if (begin > 0) {
      std::memmove(buffer.get(), buffer.get() + begin, filled - begin);
      filled -= begin;
      begin = 0;
    }
    if (filled == capacity) {  // One line fills the block: grow it.
      std::unique_ptr<char[]> larger(new char[2 * capacity]);
      std::memcpy(larger.get(), buffer.get(), filled);
      buffer = std::move(larger);
      capacity *= 2;
    }
    const size_t got =
        std::fread(buffer.get() + filled, 1, capacity - filled, file);
    if (std::ferror(file)) {
      *error = path + ": cannot read file";
      return false;
    }
    read_bytes += got;
    if (read_bytes > max_bytes) {
      *error =
          path + ": file too large (more than " + SizeInWords(max_bytes) + ")";
      return false;
    }
    filled += got;
    if (first_block && (filled >= 3 || got == 0)) {
      first_block = false;
      bom = HasUtf8Bom(std::string_view(buffer.get(), filled));
      if (bom) begin = 3;
    }
    const bool at_eof = got == 0;
    if (!first_block) {
      const std::string_view window(buffer.get() + begin, filled - begin);
      begin += scanner->Feed(window, at_eof);
    }
    if (at_eof) break;
  }
  *total_bytes = read_bytes - (bom ? 3 : 0);
  return true;
}

// The number of "\n" in the rest of 'file', which is then rewound: a bound
// on the rows, read in blocks like the scan.
size_t CountLines(std::FILE* file) {
  std::unique_ptr<char[]> buffer(new char[kBlockBytes]);
  size_t lines = 0;
  size_t got = 0;
  while ((got = std::fread(buffer.get(), 1, kBlockBytes, file)) > 0) {
    lines += CountNewlines(std::string_view(buffer.get(), got));
  }
  std::clearerr(file);
  std::rewind(file);
  return lines;
}

}  // namespace

bool ScanCsv(std::string_view content,
             const std::string& file,
             const CsvOptions& options,
             CsvVisitor* visitor,
             std::string* error) {
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the
  // header.
  const std::string_view text =
      HasUtf8Bom(content) ? content.substr(3) : content;
  size_t max_rows = 0;
  if (options.count_rows) {
    max_rows = CountNewlines(text) + 1;
  }
  Scanner scanner(file, options, visitor, max_rows);
  scanner.Feed(text, /*at_eof=*/true);
  return scanner.Finish(text.size(), error);
}

bool ScanCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvVisitor* visitor,
                 std::string* error) {
  // The refusals (missing, not a regular file, unreadable, too large) are
  // util's, shared by every reader of user files.
  InputFile input;
  if (!OpenInputFile(path,
                     options.max_bytes,
                     /*directory_allowed=*/false,
                     &input,
                     error)) {
    return false;
  }
  // A file of less than a block is read in one go and scanned in memory:
  // one read, no line count from the disk.
  if (input.size_bytes < kBlockBytes) {
    std::string content;
    return ReadAndClose(path, input, options.max_bytes, &content, error) &&
           ScanCsv(content, path, options, visitor, error);
  }
  std::FILE* const file = ::fdopen(input.fd, "rb");
  if (file == nullptr) {
    *error = path + ": cannot open file: " + std::strerror(errno);
    ::close(input.fd);
    return false;
  }
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(file,
                                                               &std::fclose);
  // Every read asks for large blocks: without a stdio buffer they go
  // straight to the block (no copy).
  std::setvbuf(file, nullptr, _IONBF, 0);
  const size_t max_rows = options.count_rows ? CountLines(file) + 1 : 0;
  Scanner scanner(path, options, visitor, max_rows);
  uint64_t total_bytes = 0;
  return FeedFile(
             path, file, options.max_bytes, &scanner, &total_bytes, error) &&
         scanner.Finish(total_bytes, error);
}

}  // namespace odocal::internal
