#include "odocal/io/csv.h"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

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
  // Binary data: any control character other than tab, and CR other than in
  // a CRLF line end.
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

  // Lines, without their "\n" or "\r\n", with their 1-based numbers.
  std::vector<std::string> lines;
  std::vector<int> line_numbers;
  size_t start = 0;
  while (start < content.size()) {
    size_t end = content.find('\n', start);
    const size_t next = end == std::string::npos ? content.size() : end + 1;
    if (end == std::string::npos) end = content.size();
    if (end > start && content[end - 1] == '\r') --end;
    lines.push_back(content.substr(start, end - start));
    line_numbers.push_back(static_cast<int>(lines.size()));
    start = next;
  }
  if (options.skip_comments_and_blank_lines) {
    size_t kept = 0;
    for (size_t i = 0; i < lines.size(); ++i) {
      const std::string trimmed = Trim(lines[i]);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      lines[kept] = lines[i];
      line_numbers[kept] = line_numbers[i];
      ++kept;
    }
    lines.resize(kept);
    line_numbers.resize(kept);
  }
  // Trailing blank lines are tolerated; blank lines between rows are not.
  size_t num_lines = lines.size();
  while (num_lines > 0 && Trim(lines[num_lines - 1]).empty()) --num_lines;
  if (num_lines == 0) {
    *error = Location(file, 1) + "file is blank";
    return false;
  }

  size_t first_row = 0;
  size_t num_columns = static_cast<size_t>(options.expected_columns);
  std::vector<std::string> names = options.column_names;
  if (options.has_header) {
    table->header = SplitFields(lines[0]);
    table->header_line = line_numbers[0];
    num_columns = table->header.size();
    names = table->header;
    first_row = 1;
  }
  for (size_t i = first_row; i < num_lines; ++i) {
    const int line_number = line_numbers[i];
    if (Trim(lines[i]).empty()) {
      *error = Location(file, line_number) + "blank line between rows";
      return false;
    }
    CsvRow row;
    row.line = line_number;
    row.fields = SplitFields(lines[i]);
    if (num_columns > 0 && row.fields.size() != num_columns) {
      if (row.fields.size() < num_columns) {
        const size_t missing = row.fields.size();
        const std::string name = missing < names.size()
                                     ? names[missing]
                                     : "column " + std::to_string(missing + 1);
        *error = Location(file, line_number) + name + ": missing (row has " +
                 std::to_string(row.fields.size()) + " fields, expected " +
                 std::to_string(num_columns) + ")";
      } else {
        *error = Location(file, line_number) + "column " +
                 std::to_string(num_columns + 1) + ": extra field (row has " +
                 std::to_string(row.fields.size()) + " fields, expected " +
                 std::to_string(num_columns) + ")";
      }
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
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    *error = path + ": cannot open file: " + std::strerror(errno);
    return false;
  }
  // Not a device, FIFO or directory: reading /dev/zero or a pipe would not end.
  if (!S_ISREG(info.st_mode)) {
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
