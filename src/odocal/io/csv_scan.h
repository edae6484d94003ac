// The one CSV scanner of odocal: a single pass over the bytes of a file that
// checks them (io/csv.h lists what is accepted and refused) and hands each
// row to a visitor as views of its fields, without a string per line or per
// field. ParseCsv and ReadCsvFile (io/csv.h) build a CsvTable on it; the run
// logs (io/run_logs.h) parse their numbers straight from the views.
//
// Errors are the same, and in the same precedence, as when the file is first
// checked for binary data as a whole, then split into rows, then the rows
// read: after the first error the scan goes on only to look for an error of
// a kind that would have been found before it (binary data anywhere; a
// ragged row or a blank line after a header or field error).
#ifndef ODOCAL_IO_CSV_SCAN_H_
#define ODOCAL_IO_CSV_SCAN_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "odocal/io/csv.h"

namespace odocal::internal {

class CsvVisitor {
 public:
  virtual ~CsvVisitor() = default;
  // Called once, before the first row: 'table' holds the file name, the
  // header (empty without one), its line and show_excerpts, no rows.
  // 'max_rows' bounds the number of rows that follow (CsvOptions::count_rows;
  // 0 when not counted). False with 'error' stops the reading.
  virtual bool OnHeader(const CsvTable& table,
                        size_t max_rows,
                        std::string* error) = 0;
  // One row of the header's width; 'fields' (trimmed) are valid during the
  // call only.
  virtual bool OnRow(const CsvTable& table,
                     int line,
                     const std::vector<std::string_view>& fields,
                     std::string* error) = 0;
  // After the last row, when the file and every row were accepted.
  virtual bool OnEnd(const CsvTable& table, std::string* error) = 0;

  // What OnLine did with a line.
  enum class LineOutcome { kNotHandled, kAccepted, kRefused };
  // An optional fast path: offered each non-empty line (without its line
  // end) after the first one while no error has been found, before it is
  // split. A visitor may return kAccepted, or kRefused with 'error', only
  // for a line that is a row (not blank, no comment), that splits at its
  // commas into the header's number of fields with no blank around them
  // and no control byte, and only with the outcome and effect OnRow would
  // have for those fields; kNotHandled (the default) sends the line the
  // usual way: split, checked, OnRow.
  virtual LineOutcome OnLine(const CsvTable& /*table*/,
                             int /*line*/,
                             std::string_view /*text*/,
                             std::string* /*error*/) {
    return LineOutcome::kNotHandled;
  }

  // OnLines' answer of a visitor that takes no runs of lines: they are not
  // offered again.
  static constexpr size_t kNoLines = static_cast<size_t>(-1);
  // An optional faster path over OnLine: offered, under OnLine's conditions,
  // the complete lines of a window: 'lines' ends with a "\n", its first line
  // is line 'first_line'. A visitor takes a run of leading lines, each one
  // without a control byte (so no CR before its "\n") and a line for which
  // OnLine would return kAccepted (never an empty one), with OnLine's
  // effect; it stops before any other line, which then goes to OnLine and
  // the usual way. Returns the bytes of the lines taken (their "\n"
  // included) and sets '*num_lines' to their number, or kNoLines (the
  // default).
  virtual size_t OnLines(const CsvTable& /*table*/,
                         int /*first_line*/,
                         std::string_view /*lines*/,
                         int* /*num_lines*/) {
    return kNoLines;
  }
};

// Scans 'content' (the bytes of the file called 'file').
bool ScanCsv(std::string_view content,
             const std::string& file,
             const CsvOptions& options,
             CsvVisitor* visitor,
             std::string* error);

// Scans the regular file at 'path' in blocks of 1 MiB (a line longer than
// that grows the block): its memory does not grow with the file. Refuses the
// file as ReadBoundedFile does (missing, not regular, unreadable, larger than
// options.max_bytes).
bool ScanCsvFile(const std::string& path,
                 const CsvOptions& options,
                 CsvVisitor* visitor,
                 std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_CSV_SCAN_H_
