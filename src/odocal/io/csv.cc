#include "odocal/io/csv.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

namespace odocal::internal {
namespace {

std::string Trim(const std::string& text) {
  size_t begin = 0;
  size_t end = text.size();
  while (begin < end && (text[begin] == ' ' || text[begin] == '\t')) ++begin;
  while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
  return text.substr(begin, end - begin);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string::npos) {
      fields.push_back(Trim(line.substr(start)));
      return fields;
    }
    fields.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string Location(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

// from_chars takes no '+': skip one, but not "+-1" or "++1". False when
// nothing is left.
bool SkipPlusSign(const char** begin, const char* end) {
  if (*begin != end && **begin == '+') {
    ++*begin;
    if (*begin != end && (**begin == '+' || **begin == '-')) return false;
  }
  return *begin != end;
}

}  // namespace

std::string QuoteForMessage(const std::string& text) {
  constexpr size_t kMaxShown = 40;
  std::string quoted = "\"";
  for (size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
      quoted += escaped;
    } else {
      quoted += static_cast<char>(c);
    }
  }
  if (text.size() > kMaxShown) quoted += "...";
  return quoted + "\"";
}

namespace {

// Refuses binary data: any control character other than tab, and CR other
// than in a CRLF line end.
bool CheckText(std::string_view content,
               const std::string& file,
               std::string* error) {
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < content.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(content[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      continue;
    }
    const bool crlf =
        c == '\r' && i + 1 < content.size() && content[i + 1] == '\n';
    if (c == '\r' && !crlf) {
      *error = Location(file, line) + "byte " +
               std::to_string(i - line_start + 1) +
               ": a line ends in CR alone (classic Mac line ends); odocal "
               "reads lines ended by LF or CR LF";
      return false;
    }
    if ((c < 0x20 && c != '\t' && !crlf) || c == 0x7f) {
      char byte[8];
      std::snprintf(byte, sizeof(byte), "0x%02x", c);
      *error = Location(file, line) + "byte " +
               std::to_string(i - line_start + 1) + ": binary data (" + byte +
               "), expected a text CSV";
      return false;
    }
  }
  return true;
}

// The lines of a file, without their "\n" or "\r\n", with their 1-based
// numbers.
struct Lines {
  std::vector<std::string> text;
  std::vector<int> numbers;
};

// Splits 'content' into lines; with 'skip_comments_and_blank_lines', drops
// blank and '#' lines. Trailing blank lines are dropped in any case.
Lines SplitLines(std::string_view content, bool skip_comments_and_blank_lines) {
  Lines lines;
  size_t start = 0;
  while (start < content.size()) {
    size_t end = content.find('\n', start);
    const size_t next = end == std::string::npos ? content.size() : end + 1;
    if (end == std::string::npos) end = content.size();
    if (end > start && content[end - 1] == '\r') --end;
    lines.text.emplace_back(content.substr(start, end - start));
    lines.numbers.push_back(static_cast<int>(lines.text.size()));
    start = next;
  }
  if (skip_comments_and_blank_lines) {
    size_t kept = 0;
    for (size_t i = 0; i < lines.text.size(); ++i) {
      const std::string trimmed = Trim(lines.text[i]);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      lines.text[kept] = lines.text[i];
      lines.numbers[kept] = lines.numbers[i];
      ++kept;
    }
    lines.text.resize(kept);
    lines.numbers.resize(kept);
  }
  size_t num_lines = lines.text.size();
  while (num_lines > 0 && Trim(lines.text[num_lines - 1]).empty()) --num_lines;
  lines.text.resize(num_lines);
  lines.numbers.resize(num_lines);
  return lines;
}

bool HasUtf8Bom(const std::string& content) {
  return content.compare(0, 3, "\xef\xbb\xbf") == 0;
}

// The separator a line uses instead of commas ("tabs", "semicolons"), or null:
// a line without commas that splits on tabs or semicolons into several fields.
const char* ForeignSeparator(const std::string& line) {
  if (line.find(',') != std::string::npos) return nullptr;
  const std::string trimmed = Trim(line);
  if (trimmed.find('\t') != std::string::npos) return "tabs";
  if (trimmed.find(';') != std::string::npos) return "semicolons";
  return nullptr;
}

// Refuses, each with its own message, what people put in a CSV's first line
// that odocal does not read: a blank or comment line before the header, and
// tabs or semicolons as separators.
bool CheckFirstLine(const Lines& lines,
                    const std::string& file,
                    const CsvOptions& options,
                    std::string* error) {
  const std::string& first = lines.text[0];
  const std::string trimmed = Trim(first);
  const std::string where = Location(file, lines.numbers[0]);
  if (options.has_header && !options.skip_comments_and_blank_lines) {
    if (trimmed.empty()) {
      *error = where +
               "blank line before the header (the header must be "
               "the first line)";
      return false;
    }
    if (trimmed[0] == '#') {
      *error = where +
               "comment line before the header (the header must be "
               "the first line; odocal CSVs have no comments)";
      return false;
    }
  }
  const bool wants_columns = options.has_header || options.expected_columns > 1;
  if (const char* separator = ForeignSeparator(first)) {
    if (wants_columns) {
      *error = where + "fields are separated by " + separator +
               "; odocal reads comma-separated values";
      return false;
    }
  }
  return true;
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

}  // namespace

bool ParseCsv(const std::string& content,
              const std::string& file,
              const CsvOptions& options,
              CsvTable* table,
              std::string* error) {
  table->file = file;
  table->header.clear();
  table->header_line = 1;
  table->rows.clear();
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the
  // header.
  const std::string_view text = HasUtf8Bom(content)
                                    ? std::string_view(content).substr(3)
                                    : std::string_view(content);
  if (text.empty()) {
    *error = Location(file, 1) + "file is empty";
    return false;
  }
  if (!CheckText(text, file, error)) return false;
  const Lines lines = SplitLines(text, options.skip_comments_and_blank_lines);
  if (lines.text.empty()) {
    *error = Location(file, 1) + "file is blank";
    return false;
  }
  if (!CheckFirstLine(lines, file, options, error)) return false;
  size_t first_row = 0;
  size_t num_columns = static_cast<size_t>(options.expected_columns);
  std::vector<std::string> names = options.column_names;
  if (options.has_header) {
    table->header = SplitFields(lines.text[0]);
    table->header_line = lines.numbers[0];
    num_columns = table->header.size();
    names = table->header;
    first_row = 1;
  }
  for (size_t i = first_row; i < lines.text.size(); ++i) {
    const int line_number = lines.numbers[i];
    if (Trim(lines.text[i]).empty()) {
      *error = Location(file, line_number) + "blank line between rows";
      return false;
    }
    CsvRow row;
    row.line = line_number;
    row.fields = SplitFields(lines.text[i]);
    if (num_columns > 0 && row.fields.size() != num_columns) {
      *error = RaggedRowError(
          file, line_number, row.fields.size(), num_columns, names);
      return false;
    }
    table->rows.push_back(std::move(row));
  }
  return true;
}

std::string SizeInWords(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30) && bytes % (uint64_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

bool ReadBoundedFile(const std::string& path,
                     uint64_t max_bytes,
                     std::string* content,
                     std::string* error) {
  std::error_code status_error;
  const std::filesystem::file_status status =
      std::filesystem::status(path, status_error);
  if (status.type() == std::filesystem::file_type::not_found) {
    *error = path + ": cannot open file: no such file";
    return false;
  }
  if (status_error) {
    *error = path + ": cannot open file: " + status_error.message();
    return false;
  }
  // Not a device, FIFO or directory: reading /dev/zero or a pipe would not end.
  if (!std::filesystem::is_regular_file(status)) {
    *error = path + ": cannot open file: not a regular file";
    return false;
  }
  // The size is checked before reading: a huge file is refused, not read.
  const uintmax_t size = std::filesystem::file_size(path, status_error);
  if (!status_error && size > max_bytes) {
    *error = path + ": file too large (" + std::to_string(size) +
             " bytes; the limit is " + SizeInWords(max_bytes) + ")";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int open_errno = errno;
    *error =
        path + ": cannot open file: " + std::strerror(open_errno) +
        (open_errno == EACCES ? " (the file exists but is not readable)" : "");
    return false;
  }
  // Read at most one byte more than the limit, in case the file grew.
  content->clear();
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    content->append(buffer, static_cast<size_t>(in.gcount()));
    if (content->size() > max_bytes) {
      *error =
          path + ": file too large (more than " + SizeInWords(max_bytes) + ")";
      return false;
    }
  }
  if (in.bad()) {
    *error = path + ": cannot read file";
    return false;
  }
  return true;
}

bool ReadCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvTable* table,
                 std::string* error) {
  std::string content;
  return ReadBoundedFile(path, options.max_bytes, &content, error) &&
         ParseCsv(content, path, options, table, error);
}

std::string CsvExcerpt(const CsvTable& table, const std::string& text) {
  return table.show_excerpts ? QuoteForMessage(text) : "(text not shown)";
}

std::string CsvHeaderMismatch(const CsvTable& table,
                              const std::vector<std::string>& expected) {
  std::string want;
  for (size_t i = 0; i < expected.size(); ++i) {
    want += (i == 0 ? "" : ",") + expected[i];
  }
  std::string got;
  for (size_t i = 0; i < table.header.size(); ++i) {
    got += (i == 0 ? "" : ",") + table.header[i];
  }
  return Location(table.file, table.header_line) + "header: expected \"" +
         want + "\", got " + CsvExcerpt(table, got);
}

bool CheckCsvHeader(const CsvTable& table,
                    const std::vector<std::string>& expected,
                    std::string* error) {
  if (table.header == expected) return true;
  *error = CsvHeaderMismatch(table, expected);
  return false;
}

bool FindCsvColumns(const CsvTable& table,
                    const std::vector<std::string>& known,
                    std::vector<int>* columns,
                    std::vector<std::string>* unknown,
                    std::string* error) {
  columns->assign(known.size(), -1);
  unknown->clear();
  // The first column of each name (a map: a header may have millions).
  std::map<std::string, size_t> first_column;
  for (size_t i = 0; i < table.header.size(); ++i) {
    const std::string& name = table.header[i];
    const auto [seen, inserted] = first_column.emplace(name, i);
    if (!inserted) {
      *error = Location(table.file, table.header_line) + "header: column " +
               std::to_string(i + 1) + " " + CsvExcerpt(table, name) +
               " repeats column " + std::to_string(seen->second + 1);
      return false;
    }
    const auto it = std::find(known.begin(), known.end(), name);
    if (it == known.end()) {
      unknown->push_back(name);
    } else {
      (*columns)[static_cast<size_t>(it - known.begin())] = static_cast<int>(i);
    }
  }
  return true;
}

std::string UnknownColumnsWarning(const CsvTable& table,
                                  const std::vector<std::string>& unknown) {
  // At most five names, each quoted short: a header of thousands of columns
  // gives one short line.
  constexpr size_t kMaxNamed = 5;
  std::string names;
  for (size_t i = 0; i < unknown.size() && i < kMaxNamed; ++i) {
    names += (i == 0 ? "" : ", ") + CsvExcerpt(table, unknown[i]);
  }
  if (unknown.size() > kMaxNamed) {
    names += " and " + std::to_string(unknown.size() - kMaxNamed) + " more";
  }
  return Location(table.file, table.header_line) + "header: " +
         (unknown.size() == 1 ? "unknown column " : "unknown columns ") +
         names + " ignored";
}

namespace {

enum class NumberParse { kOk, kNotANumber, kOutOfRange };

template <typename Number>
NumberParse ParseNumber(const std::string& text, Number* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!SkipPlusSign(&begin, end)) return NumberParse::kNotANumber;
  const auto result = std::from_chars(begin, end, *value);
  if (result.ptr != end) return NumberParse::kNotANumber;
  if (result.ec == std::errc::result_out_of_range) {
    return NumberParse::kOutOfRange;
  }
  return result.ec == std::errc() ? NumberParse::kOk : NumberParse::kNotANumber;
}

}  // namespace

bool ParseDouble(const std::string& text, double* value, bool* out_of_range) {
  const NumberParse parse = ParseNumber(text, value);
  if (out_of_range != nullptr) {
    *out_of_range = parse == NumberParse::kOutOfRange;
  }
  return parse == NumberParse::kOk;
}

bool ParseFiniteDouble(const std::string& text, double* value) {
  return ParseDouble(text, value) && std::isfinite(*value);
}

bool ParseInt64(const std::string& text, int64_t* value, bool* out_of_range) {
  const NumberParse parse = ParseNumber(text, value);
  if (out_of_range != nullptr) {
    *out_of_range = parse == NumberParse::kOutOfRange;
  }
  return parse == NumberParse::kOk;
}

std::string CsvLocation(const CsvTable& table, const CsvRow& row) {
  return Location(table.file, row.line);
}

bool CsvFiniteDouble(const CsvTable& table,
                     const CsvRow& row,
                     int column,
                     const std::string& column_name,
                     double* value,
                     std::string* error) {
  const std::string& text = row.fields[static_cast<size_t>(column)];
  bool out_of_range = false;
  if (!ParseDouble(text, value, &out_of_range)) {
    *error = CsvLocation(table, row) + column_name +
             (out_of_range ? ": number out of range of a double, got "
                           : ": expected a number, got ") +
             CsvExcerpt(table, text);
    return false;
  }
  if (!std::isfinite(*value)) {
    *error = CsvLocation(table, row) + column_name +
             ": expected a finite number, got " + CsvExcerpt(table, text);
    return false;
  }
  return true;
}

bool CsvInt64(const CsvTable& table,
              const CsvRow& row,
              int column,
              const std::string& column_name,
              int64_t* value,
              std::string* error) {
  const std::string& text = row.fields[static_cast<size_t>(column)];
  bool out_of_range = false;
  if (!ParseInt64(text, value, &out_of_range)) {
    *error = CsvLocation(table, row) + column_name +
             ": expected an integer, got " + CsvExcerpt(table, text) +
             (out_of_range ? " (out of range of int64)" : "");
    return false;
  }
  return true;
}

}  // namespace odocal::internal
