// A strict reader for the small numeric CSV files of odocal datasets.
//
// Accepted: fields separated by ',', lines ended by "\n" or "\r\n" (the last
// one may lack it), spaces and tabs around a field ignored, no quoting, a
// UTF-8 byte order mark before the first line.
// Refused, with one line "<file>:<line>: <column>: <what>": a NUL byte or
// another control character (binary data), a CR not followed by LF (CR-only
// line ends), a blank or comment line before the header, a first line whose
// fields are separated by tabs or semicolons, a blank line between rows, a
// row whose field count differs from the header's (or from
// 'expected_columns'), and, through the typed parsers below, fields that are
// not exactly a number. Optionally (CsvOptions::skip_comments_and_blank_lines)
// '#' comment lines and blank lines are skipped instead.
#ifndef ODOCAL_IO_CSV_H_
#define ODOCAL_IO_CSV_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "odocal/files.h"

namespace odocal::internal {

// Largest CSV file read (bytes): 256 MiB, about 10 million encoder samples of
// "t_s,left_ticks,right_ticks", which take about 240 MB of memory to load
// (24 bytes per sample; docs/datasets.md, docs/performance.md).
constexpr uint64_t kMaxCsvBytes = uint64_t{256} << 20;

struct CsvRow {
  int line = 0;  // 1-based line number in the file.
  std::vector<std::string> fields;
};

struct CsvTable {
  std::string file;                 // The name used in error messages.
  std::vector<std::string> header;  // Empty when read without a header.
  int header_line = 1;              // 1-based line of the header.
  std::vector<CsvRow> rows;         // Data rows (without the header).
  // False for a file outside the dataset directory: messages then quote
  // nothing of its content (CsvExcerpt).
  bool show_excerpts = true;
};

struct CsvOptions {
  bool has_header = true;
  // Without a header: the number of fields every row must have; 0 accepts
  // any number per row (e.g. OptiOdom's padded metadata file).
  int expected_columns = 0;
  // Without a header: the column names used in messages about a short row.
  std::vector<std::string> column_names;
  // Skip blank lines and lines whose first non-blank character is '#'
  // anywhere in the file (also before the header) instead of refusing blank
  // lines between rows; line numbers in messages stay those of the file.
  bool skip_comments_and_blank_lines = false;
  // ReadCsvFile refuses a larger file from its size, before reading it.
  uint64_t max_bytes = kMaxCsvBytes;
  // Copied to CsvTable::show_excerpts.
  bool show_excerpts = true;
  // The scanner (io/csv_scan.h) first counts the lines of the file, so that
  // its visitor can reserve the rows (one more read of the bytes, no memory).
  bool count_rows = false;
};

// Splits 'content' (the bytes of the file called 'file') into rows. Returns
// false with a one-line 'error' on empty input, binary data, blank lines
// between rows or ragged rows.
bool ParseCsv(std::string_view content,
              const std::string& file,
              const CsvOptions& options,
              CsvTable* table,
              std::string* error);

// Reads the whole regular file at 'path' into '*content'. Refuses, naming
// 'path': a missing file ("cannot open file: no such file"), one that is not
// a regular file, an unreadable one ("...: Permission denied (the file exists
// but is not readable)") and one larger than 'max_bytes', from its size before
// reading anything.
bool ReadBoundedFile(const std::string& path,
                     uint64_t max_bytes,
                     std::string* content,
                     std::string* error);

// Reads the regular file open as 'file' (OpenInputFile of 'path', whose
// fstat gave file.size_bytes) from its position to its end into
// '*content', then closes it: "<path>: file too large (more than ...)" past
// 'max_bytes' (the file grew), "<path>: cannot read file" on a read error.
bool ReadAndClose(const std::string& path,
                  const InputFile& file,
                  uint64_t max_bytes,
                  std::string* content,
                  std::string* error);

// "1 GiB", "1 MiB" or "N bytes".
std::string SizeInWords(uint64_t bytes);

// Reads the file at 'path' (ReadBoundedFile, at most options.max_bytes) and
// parses it (errors name 'path').
bool ReadCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvTable* table,
                 std::string* error);

// Checks that the header is exactly 'expected' (e.g. {"t_s", "left_ticks",
// "right_ticks"}).
bool CheckCsvHeader(const CsvTable& table,
                    const std::vector<std::string>& expected,
                    std::string* error);

// "<file>:<header line>: header: expected \"a,b,c\", got \"<header>\"".
std::string CsvHeaderMismatch(const CsvTable& table,
                              const std::vector<std::string>& expected);

// Matches the header by name, in any order: (*columns)[i] is the column of
// known[i], or -1 when the header lacks it; header names not in 'known' go to
// '*unknown', in header order. Refuses a name the header gives twice.
bool FindCsvColumns(const CsvTable& table,
                    const std::vector<std::string>& known,
                    std::vector<int>* columns,
                    std::vector<std::string>* unknown,
                    std::string* error);

// The one warning about ignored columns: "<file>:<line>: header: unknown
// columns \"a\", \"b\" ignored" (at most five named, then "and N more").
std::string UnknownColumnsWarning(const CsvTable& table,
                                  const std::vector<std::string>& unknown);

// Strict number parsers: the whole text must be a number. ParseFiniteDouble
// also refuses nan and inf; ParseInt64 refuses anything but an optional sign
// and decimal digits that fit in int64_t. '*out_of_range' (when not null)
// tells a well-formed number beyond the type's range (1e400, 1e-400,
// 9223372036854775808) from text that is no number.
bool ParseDouble(std::string_view text,
                 double* value,
                 bool* out_of_range = nullptr);
bool ParseFiniteDouble(std::string_view text, double* value);
bool ParseInt64(std::string_view text,
                int64_t* value,
                bool* out_of_range = nullptr);

// Field accessors that produce "<file>:<line>: <column>: expected ..., got
// \"<text>\"" errors ("number out of range of a double" for 1e400; "(out of
// range of int64)" after an integer beyond int64).
bool CsvFiniteDouble(const CsvTable& table,
                     const CsvRow& row,
                     int column,
                     const std::string& column_name,
                     double* value,
                     std::string* error);
bool CsvInt64(const CsvTable& table,
              const CsvRow& row,
              int column,
              const std::string& column_name,
              int64_t* value,
              std::string* error);

// The same for the field 'text' of line 'line' (io/csv_scan.h).
bool CsvFieldFiniteDouble(const CsvTable& table,
                          int line,
                          std::string_view text,
                          const std::string& column_name,
                          double* value,
                          std::string* error);
bool CsvFieldInt64(const CsvTable& table,
                   int line,
                   std::string_view text,
                   const std::string& column_name,
                   int64_t* value,
                   std::string* error);

// "<file>:<line>: " for messages about a row.
std::string CsvLocation(const CsvTable& table, const CsvRow& row);
std::string CsvLocation(const CsvTable& table, int line);

// Quotes 'text' for an error message: at most 40 characters, non-printable
// bytes as \xNN.
std::string QuoteForMessage(std::string_view text);

// QuoteForMessage(text), or "(text not shown)" when the table's file is
// outside the dataset directory (CsvTable::show_excerpts).
std::string CsvExcerpt(const CsvTable& table, std::string_view text);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_CSV_H_
