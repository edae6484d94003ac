#include "odocal/io/csv.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <string_view>
#include <utility>

#include "odocal/files.h"
#include "odocal/io/csv_scan.h"

namespace odocal::internal {
namespace {

std::string Location(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

}  // namespace

std::string QuoteForMessage(std::string_view text) {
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

// Collects the rows of a scan into a CsvTable.
class TableBuilder : public CsvVisitor {
 public:
  explicit TableBuilder(CsvTable* table) : table_(table) {}

  bool OnHeader(const CsvTable& table,
                size_t /*max_rows*/,
                std::string* /*error*/) override {
    *table_ = table;
    return true;
  }
  bool OnRow(const CsvTable& /*table*/,
             int line,
             const std::vector<std::string_view>& fields,
             std::string* /*error*/) override {
    CsvRow row;
    row.line = line;
    row.fields.assign(fields.begin(), fields.end());
    table_->rows.push_back(std::move(row));
    return true;
  }
  bool OnEnd(const CsvTable& /*table*/, std::string* /*error*/) override {
    return true;
  }

 private:
  CsvTable* const table_;
};

void ResetTable(const std::string& file, CsvTable* table) {
  table->file = file;
  table->header.clear();
  table->header_line = 1;
  table->rows.clear();
}

}  // namespace

bool ParseCsv(std::string_view content,
              const std::string& file,
              const CsvOptions& options,
              CsvTable* table,
              std::string* error) {
  ResetTable(file, table);
  TableBuilder builder(table);
  return ScanCsv(content, file, options, &builder, error);
}

std::string SizeInWords(uint64_t bytes) { return FormatByteSize(bytes); }

namespace {

// One read of size + 1 bytes meets the end of a
// file that did not change: a read of a regular file returns less than asked
// only at its end (or when a signal interrupts it), so a short read that
// brings the content to 'size' is the end, without a read that returns 0.
// Otherwise (the file grew, shrank, or reports no size, as /proc files do)
// reads on until one returns 0, in blocks of 64 KiB, at most one past the
// limit.
// The reading of ReadAndClose, on 'fd' of fstat size 'size'.
bool ReadToEnd(const std::string& path,
               int fd,
               uint64_t max_bytes,
               uint64_t size,
               std::string* content,
               std::string* error) {
  content->clear();
  size_t request = static_cast<size_t>(std::min(size, max_bytes)) + 1;
  for (;;) {
    const size_t old_size = content->size();
    content->resize(old_size + request);
    const ssize_t got = ::read(fd, content->data() + old_size, request);
    const int read_errno = errno;  // Before resize, which may allocate.
    content->resize(old_size + static_cast<size_t>(std::max<ssize_t>(got, 0)));
    if (got < 0 && read_errno == EINTR) continue;
    if (got < 0) {
      *error = path + ": cannot read file";
      return false;
    }
    if (content->size() > max_bytes) {
      *error =
          path + ": file too large (more than " + SizeInWords(max_bytes) + ")";
      return false;
    }
    if (got == 0) return true;
    const bool short_read = static_cast<size_t>(got) < request;
    if (short_read && content->size() == size) return true;
    request = content->size() < size
                  ? static_cast<size_t>(size - content->size()) + 1
                  : size_t{1} << 16;
  }
}

}  // namespace

bool ReadAndClose(const std::string& path,
                  const InputFile& file,
                  uint64_t max_bytes,
                  std::string* content,
                  std::string* error) {
  const bool read =
      ReadToEnd(path, file.fd, max_bytes, file.size_bytes, content, error);
  ::close(file.fd);
  return read;
}

bool ReadBoundedFile(const std::string& path,
                     uint64_t max_bytes,
                     std::string* content,
                     std::string* error) {
  InputFile input;
  return OpenInputFile(
             path, max_bytes, /*directory_allowed=*/false, &input, error) &&
         ReadAndClose(path, input, max_bytes, content, error);
}

bool ReadCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvTable* table,
                 std::string* error) {
  ResetTable(path, table);
  TableBuilder builder(table);
  return ScanCsvFile(path, options, &builder, error);
}

std::string CsvExcerpt(const CsvTable& table, std::string_view text) {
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

std::string CsvLocation(const CsvTable& table, const CsvRow& row) {
  return Location(table.file, row.line);
}

std::string CsvLocation(const CsvTable& table, int line) {
  return Location(table.file, line);
}

bool CsvFieldFiniteDouble(const CsvTable& table,
                          int line,
                          std::string_view text,
                          const std::string& column_name,
                          double* value,
                          std::string* error) {
  bool out_of_range = false;
  if (!ParseDouble(text, value, &out_of_range)) {
    *error = CsvLocation(table, line) + column_name +
             (out_of_range ? ": number out of range of a double, got "
                           : ": expected a number, got ") +
             CsvExcerpt(table, text);
    return false;
  }
  if (!std::isfinite(*value)) {
    *error = CsvLocation(table, line) + column_name +
             ": expected a finite number, got " + CsvExcerpt(table, text);
    return false;
  }
  return true;
}

bool CsvFieldInt64(const CsvTable& table,
                   int line,
                   std::string_view text,
                   const std::string& column_name,
                   int64_t* value,
                   std::string* error) {
  bool out_of_range = false;
  if (!ParseInt64(text, value, &out_of_range)) {
    *error = CsvLocation(table, line) + column_name +
             ": expected an integer, got " + CsvExcerpt(table, text) +
             (out_of_range ? " (out of range of int64)" : "");
    return false;
  }
  return true;
}

bool CsvFiniteDouble(const CsvTable& table,
                     const CsvRow& row,
                     int column,
                     const std::string& column_name,
                     double* value,
                     std::string* error) {
  return CsvFieldFiniteDouble(table,
                              row.line,
                              row.fields[static_cast<size_t>(column)],
                              column_name,
                              value,
                              error);
}

bool CsvInt64(const CsvTable& table,
              const CsvRow& row,
              int column,
              const std::string& column_name,
              int64_t* value,
              std::string* error) {
  return CsvFieldInt64(table,
                       row.line,
                       row.fields[static_cast<size_t>(column)],
                       column_name,
                       value,
                       error);
}

}  // namespace odocal::internal
