#include "odocal/io/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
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
bool CheckText(const std::string& content,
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
Lines SplitLines(const std::string& content,
                 bool skip_comments_and_blank_lines) {
  Lines lines;
  size_t start = 0;
  while (start < content.size()) {
    size_t end = content.find('\n', start);
    const size_t next = end == std::string::npos ? content.size() : end + 1;
    if (end == std::string::npos) end = content.size();
    if (end > start && content[end - 1] == '\r') --end;
    lines.text.push_back(content.substr(start, end - start));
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
  if (content.empty()) {
    *error = Location(file, 1) + "file is empty";
    return false;
  }
  if (!CheckText(content, file, error)) return false;
  const Lines lines =
      SplitLines(content, options.skip_comments_and_blank_lines);
  if (lines.text.empty()) {
    *error = Location(file, 1) + "file is blank";
    return false;
  }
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

bool ReadCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvTable* table,
                 std::string* error) {
  std::error_code status_error;
  const std::filesystem::file_status status =
      std::filesystem::status(path, status_error);
  if (status_error) {
    *error = path + ": cannot open file: " + status_error.message();
    return false;
  }
  // Not a device, FIFO or directory: reading /dev/zero or a pipe would not end.
  if (!std::filesystem::is_regular_file(status)) {
    *error = path + ": cannot open file: not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open file: " + std::strerror(errno);
    return false;
  }
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) {
    *error = path + ": cannot read file";
    return false;
  }
  return ParseCsv(content.str(), path, options, table, error);
}

bool CheckCsvHeader(const CsvTable& table,
                    const std::vector<std::string>& expected,
                    std::string* error) {
  if (table.header == expected) return true;
  std::string want;
  for (size_t i = 0; i < expected.size(); ++i) {
    want += (i == 0 ? "" : ",") + expected[i];
  }
  std::string got;
  for (size_t i = 0; i < table.header.size(); ++i) {
    got += (i == 0 ? "" : ",") + table.header[i];
  }
  *error = Location(table.file, table.header_line) + "header: expected \"" +
           want + "\", got " + QuoteForMessage(got);
  return false;
}

bool ParseDouble(const std::string& text, double* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!SkipPlusSign(&begin, end)) return false;
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

bool ParseFiniteDouble(const std::string& text, double* value) {
  return ParseDouble(text, value) && std::isfinite(*value);
}

bool ParseInt64(const std::string& text, int64_t* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!SkipPlusSign(&begin, end)) return false;
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end;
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
  if (!ParseDouble(text, value)) {
    *error = CsvLocation(table, row) + column_name +
             ": expected a number, got " + QuoteForMessage(text);
    return false;
  }
  if (!std::isfinite(*value)) {
    *error = CsvLocation(table, row) + column_name +
             ": expected a finite number, got " + QuoteForMessage(text);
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
  if (!ParseInt64(text, value)) {
    *error = CsvLocation(table, row) + column_name +
             ": expected an integer, got " + QuoteForMessage(text);
    return false;
  }
  return true;
}

}  // namespace odocal::internal
