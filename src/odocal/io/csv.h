// A strict reader for the small numeric CSV files of odocal datasets.
//
// Accepted: fields separated by ',', lines ended by "\n" or "\r\n" (the last
// one may lack it), spaces and tabs around a field ignored, no quoting.
// Refused, with one line "<file>:<line>: <column>: <what>": a NUL byte or
// another control character (binary data), a blank line between rows, a row
// whose field count differs from the header's (or from 'expected_columns'),
// and, through the typed parsers below, fields that are not exactly a number.
// Optionally (CsvOptions::skip_comments_and_blank_lines) '#' comment lines and
// blank lines are skipped instead.
#ifndef ODOCAL_IO_CSV_H_
#define ODOCAL_IO_CSV_H_

#include <cstdint>
#include <string>
#include <vector>

namespace odocal::internal {

struct CsvRow {
  int line = 0;  // 1-based line number in the file.
  std::vector<std::string> fields;
};

struct CsvTable {
  std::string file;                 // The name used in error messages.
  std::vector<std::string> header;  // Empty when read without a header.
  int header_line = 1;              // 1-based line of the header.
  std::vector<CsvRow> rows;         // Data rows (without the header).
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
};

// Splits 'content' (the bytes of the file called 'file') into rows. Returns
// false with a one-line 'error' on empty input, binary data, blank lines
// between rows or ragged rows.
bool ParseCsv(const std::string& content,
              const std::string& file,
              const CsvOptions& options,
              CsvTable* table,
              std::string* error);

// Reads the file at 'path' and parses it (errors name 'path').
bool ReadCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvTable* table,
                 std::string* error);

// Checks that the header is exactly 'expected' (e.g. {"t_s", "left_ticks",
// "right_ticks"}).
bool CheckCsvHeader(const CsvTable& table,
                    const std::vector<std::string>& expected,
                    std::string* error);

// Strict number parsers: the whole text must be a number. ParseFiniteDouble
// also refuses nan and inf; ParseInt64 refuses anything but an optional sign
// and decimal digits that fit in int64_t.
bool ParseDouble(const std::string& text, double* value);
bool ParseFiniteDouble(const std::string& text, double* value);
bool ParseInt64(const std::string& text, int64_t* value);

// Field accessors that produce "<file>:<line>: <column>: expected ..., got
// \"<text>\"" errors.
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

// "<file>:<line>: " for messages about a row.
std::string CsvLocation(const CsvTable& table, const CsvRow& row);

// Quotes 'text' for an error message: at most 40 characters, non-printable
// bytes as \xNN.
std::string QuoteForMessage(const std::string& text);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_CSV_H_
