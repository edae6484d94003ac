// Encoder and ground-truth logs of a run; see io/run_logs.h.
#include "odocal/io/run_logs.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/files.h"
#include "odocal/io/csv.h"
#include "odocal/io/csv_number.h"
#include "odocal/io/csv_scan.h"
#include "odocal/io/run_log_rows.h"

namespace odocal::internal {
namespace {

// Finds the columns 'known' by name in the header (-1: absent). Unknown
// columns give one warning.
bool FindLogColumns(const CsvTable& table,
                    const std::vector<std::string>& known,
                    std::vector<int>* columns,
                    std::vector<std::string>* warnings,
                    std::string* error) {
  std::vector<std::string> unknown;
  if (!FindCsvColumns(table, known, columns, &unknown, error)) return false;
  if (!unknown.empty() && warnings != nullptr) {
    warnings->push_back(UnknownColumnsWarning(table, unknown));
  }
  return true;
}

// The options of a log scan: a header, the lines counted first to reserve
// the samples, excerpts as 'options' says.
CsvOptions LogCsvOptions(const RunLogOptions& options) {
  CsvOptions csv;
  csv.show_excerpts = options.show_excerpts;
  csv.count_rows = true;
  return csv;
}

// The columns of an encoder log: t_s and one pair, ticks or wheel angles.
struct EncoderColumns {
  int t_s = -1;
  int left = -1;
  int right = -1;
  bool radians = false;
};

bool FindEncoderColumns(const CsvTable& table,
                        const std::vector<int>& found,
                        EncoderColumns* columns,
                        std::string* error) {
  // 'found' follows kEncoderColumns: t_s, left_ticks, right_ticks, left_rad,
  // right_rad.
  const bool ticks = found[1] >= 0 && found[2] >= 0;
  const bool radians = found[3] >= 0 && found[4] >= 0;
  if (ticks && radians) {
    *error = table.file + ":" + std::to_string(table.header_line) +
             ": header: both left_ticks,right_ticks and left_rad,right_rad; "
             "give one pair";
    return false;
  }
  if (found[0] < 0 || (!ticks && !radians)) {
    *error = CsvHeaderMismatch(table, {"t_s", "left_ticks", "right_ticks"}) +
             " (columns in any order; left_rad,right_rad for wheel angles)";
    return false;
  }
  columns->t_s = found[0];
  columns->radians = radians;
  columns->left = radians ? found[3] : found[1];
  columns->right = radians ? found[4] : found[2];
  return true;
}

// The raw count of one wheel: an integer or, when 'counts_per_rev' > 0, an
// angle in radians converted to counts.
bool ReadWheelCount(const CsvTable& table,
                    int line,
                    const std::vector<std::string_view>& fields,
                    int column,
                    double counts_per_rev,
                    int64_t* count,
                    std::string* error) {
  const std::string& name = table.header[static_cast<size_t>(column)];
  const std::string_view text = fields[static_cast<size_t>(column)];
  if (counts_per_rev <= 0.0) {
    return CsvFieldInt64(table, line, text, name, count, error);
  }
  double angle_rad = 0.0;
  if (!CsvFieldFiniteDouble(table, line, text, name, &angle_rad, error)) {
    return false;
  }
  const double ticks = std::round(angle_rad / RadiansPerCount(counts_per_rev));
  // 2^63 and beyond do not fit in int64.
  if (!(std::fabs(ticks) < 9.2e18)) {
    *error = CsvLocation(table, line) + name +
             ": out of range once converted to counts (" +
             CsvExcerpt(table, text) + " rad at counts_per_rev " +
             FormatDouble(counts_per_rev) + ")";
    return false;
  }
  *count = static_cast<int64_t>(ticks);
  return true;
}

}  // namespace

int64_t UnwrapCounterDelta(int64_t previous,
                           int64_t current,
                           int counter_bits) {
  return UnwrapDelta(previous, current, counter_bits);
}

namespace {

// An encoder log, read row by row into cumulative counts.
class EncoderLogReader : public CsvVisitor {
 public:
  EncoderLogReader(const RunLogOptions& options,
                   std::vector<EncoderSample>* log,
                   std::vector<std::string>* warnings)
      : options_(options), log_(log), warnings_(warnings) {}

  bool OnHeader(const CsvTable& table,
                size_t max_rows,
                std::string* error) override {
    std::vector<int> found;
    if (!FindLogColumns(
            table,
            {"t_s", "left_ticks", "right_ticks", "left_rad", "right_rad"},
            &found,
            warnings_,
            error) ||
        !FindEncoderColumns(table, found, &columns_, error)) {
      return false;
    }
    if (columns_.radians && !(options_.counts_per_rev > 0.0)) {
      *error =
          table.file + ": left_rad/right_rad: wheel angles need counts_per_rev";
      return false;
    }
    counts_per_rev_ = columns_.radians ? options_.counts_per_rev : 0.0;
    // Angles do not wrap.
    counter_bits_ = columns_.radians ? 0 : options_.counter_bits;
    three_count_columns_ = !columns_.radians && table.header.size() == 3;
    log_->reserve(max_rows);
    return true;
  }

  // The common row "t_s,left_ticks,right_ticks" (the three in any order, no
  // blanks), parsed as it is split; anything else goes to OnRow.
  LineOutcome OnLine(const CsvTable& table,
                     int line,
                     std::string_view text,
                     std::string* error) override {
    if (!three_count_columns_) return LineOutcome::kNotHandled;
    EncoderSample sample;
    int64_t counts[3] = {0, 0, 0};  // By column; the t_s one is unused.
    if (!ParseLine(text, &sample.t_s, counts)) {
      return LineOutcome::kNotHandled;
    }
    return AcceptRow(table,
                     line,
                     counts[columns_.left],
                     counts[columns_.right],
                     sample,
                     error)
               ? LineOutcome::kAccepted
               : LineOutcome::kRefused;
  }

  // OnLine over a run of lines, in one loop: a line of the short forms
  // (csv_number.h) is read in place up to its "\n", any other one by
  // ParseLine. Stops before a line OnLine would not accept.
  size_t OnLines(const CsvTable& table,
                 int first_line,
                 std::string_view lines,
                 int* num_lines) override {
    if (!three_count_columns_) return kNoLines;
    switch (columns_.t_s) {  // The loop for the column of t_s.
      case 0:
        return TakeLines<0>(table, first_line, lines, num_lines);
      case 1:
        return TakeLines<1>(table, first_line, lines, num_lines);
      default:
        return TakeLines<2>(table, first_line, lines, num_lines);
    }
  }

  bool OnRow(const CsvTable& table,
             int line,
             const std::vector<std::string_view>& fields,
             std::string* error) override {
    EncoderSample sample;
    int64_t left = 0;
    int64_t right = 0;
    if (!CsvFieldFiniteDouble(table,
                              line,
                              fields[static_cast<size_t>(columns_.t_s)],
                              "t_s",
                              &sample.t_s,
                              error) ||
        !ReadWheelCount(table,
                        line,
                        fields,
                        columns_.left,
                        counts_per_rev_,
                        &left,
                        error) ||
        !ReadWheelCount(table,
                        line,
                        fields,
                        columns_.right,
                        counts_per_rev_,
                        &right,
                        error)) {
      return false;
    }
    return AcceptRow(table, line, left, right, sample, error);
  }

  bool OnEnd(const CsvTable& table, std::string* error) override {
    return times_.Check(table, error);
  }

 private:
  // Appends the sample of the parsed row and checks its time.
  bool AcceptRow(const CsvTable& table,
                 int line,
                 int64_t left,
                 int64_t right,
                 EncoderSample sample,
                 std::string* error) {
    if (!AppendCounts(table,
                      line,
                      counter_bits_,
                      left,
                      right,
                      &raw_left_,
                      &raw_right_,
                      sample,
                      log_,
                      error)) {
      return false;
    }
    times_.Add(table, line, sample.t_s);
    return true;
  }

  // OnLines with t_s in column 'kTimeColumn'.
  template <int kTimeColumn>
  size_t TakeLines(const CsvTable& table,
                   int first_line,
                   std::string_view lines,
                   int* num_lines) {
    const char* p = lines.data();
    const char* const end = p + lines.size();  // end[-1] is the last "\n".
    int taken = 0;
    std::string refused;  // Not kept: OnLine gives the error again.
    while (p != end) {
      EncoderSample sample;
      int64_t counts[3] = {0, 0, 0};
      const char* next =
          ScanShortLine<kTimeColumn>(p, end, &sample.t_s, counts);
      if (next == nullptr) {
        const char* const line_end =
            static_cast<const char*>(std::memchr(p, '\n', end - p));
        if (line_end == p ||
            !ParseLine(
                std::string_view(p, line_end - p), &sample.t_s, counts)) {
          break;
        }
        next = line_end + 1;
      }
      if (!AcceptRow(table,
                     first_line + taken,
                     counts[columns_.left],
                     counts[columns_.right],
                     sample,
                     &refused)) {
        break;
      }
      p = next;
      ++taken;
    }
    *num_lines = taken;
    return static_cast<size_t>(p - lines.data());
  }

  // Reads the three fields of the row 'text' (no line end) into 't_s' and
  // 'counts' (by column; the t_s one unused); false for anything else
  // (blanks, a control byte, text, nan or inf, too few or many fields).
  bool ParseLine(std::string_view text, double* t_s, int64_t* counts) const {
    const char* p = text.data();
    const char* const end = p + text.size();
    for (int column = 0; column < 3; ++column) {
      if (column > 0) {
        if (p == end) return false;  // Too few fields.
        ++p;                         // The ','.
      }
      p = column == columns_.t_s ? ParseDoubleField(p, end, t_s)
                                 : ParseInt64Field(p, end, &counts[column]);
      if (p == nullptr) return false;  // No number.
    }
    return p == end && std::isfinite(*t_s);  // No more fields, no nan/inf.
  }

  // The line at 'p' when its three fields are of the short forms that
  // ScanShortDecimal and ScanShortCount read exactly, each ended by ',' and
  // the last by "\n" (before 'end', so they need not look at it): what
  // ParseLine gives for the line.
  // Returns the byte after the "\n", or null (the line may still be a row).
  template <int kTimeColumn>
  const char* ScanShortLine(const char* p,
                            const char* end,
                            double* t_s,
                            int64_t* counts) const {
    for (int column = 0; column < 3; ++column) {
      const char separator = column < 2 ? ',' : '\n';
      if (column == kTimeColumn) {
        const ShortDecimal decimal = ScanShortDecimal<false>(p, end);
        if (!decimal.exact || *decimal.stop != separator) return nullptr;
        *t_s = decimal.value;
        p = decimal.stop + 1;
      } else {
        const ShortCount count = ScanShortCount<false>(p, end);
        if (!count.exact || *count.stop != separator) return nullptr;
        counts[column] = count.value;
        p = count.stop + 1;
      }
    }
    return p;
  }

  const RunLogOptions& options_;
  std::vector<EncoderSample>* const log_;
  std::vector<std::string>* const warnings_;
  EncoderColumns columns_;
  double counts_per_rev_ = 0.0;
  int counter_bits_ = 0;
  bool three_count_columns_ = false;  // Header t_s and the ticks only.
  int64_t raw_left_ = 0;              // The last raw counts, before unwrapping.
  int64_t raw_right_ = 0;
  RowTimes times_;
};

// The columns of a ground-truth trajectory, in the order of its samples.
const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string>* const columns =
      new std::vector<std::string>{"t_s", "x_m", "y_m", "yaw_rad"};
  return *columns;
}

// A ground-truth trajectory "t_s,x_m,y_m,yaw_rad", read row by row.
class TrajectoryLogReader : public CsvVisitor {
 public:
  TrajectoryLogReader(std::vector<TrajectorySample>* trajectory,
                      std::vector<std::string>* warnings)
      : trajectory_(trajectory), warnings_(warnings) {}

  bool OnHeader(const CsvTable& table,
                size_t max_rows,
                std::string* error) override {
    if (!FindLogColumns(
            table, TrajectoryColumns(), &columns_, warnings_, error)) {
      return false;
    }
    if (std::find(columns_.begin(), columns_.end(), -1) != columns_.end()) {
      *error = CsvHeaderMismatch(table, TrajectoryColumns()) +
               " (columns in any order)";
      return false;
    }
    trajectory_->reserve(max_rows);
    return true;
  }

  bool OnRow(const CsvTable& table,
             int line,
             const std::vector<std::string_view>& fields,
             std::string* error) override {
    TrajectorySample sample;
    double* values[] = {&sample.t_s,
                        &sample.T_w_b.x_m,
                        &sample.T_w_b.y_m,
                        &sample.T_w_b.yaw_rad};
    for (size_t i = 0; i < TrajectoryColumns().size(); ++i) {
      if (!CsvFieldFiniteDouble(table,
                                line,
                                fields[static_cast<size_t>(columns_[i])],
                                TrajectoryColumns()[i],
                                values[i],
                                error)) {
        return false;
      }
    }
    times_.Add(table, line, sample.t_s);
    trajectory_->push_back(sample);
    return true;
  }

  bool OnEnd(const CsvTable& table, std::string* error) override {
    return times_.Check(table, error);
  }

 private:
  std::vector<TrajectorySample>* const trajectory_;
  std::vector<std::string>* const warnings_;
  std::vector<int> columns_;
  RowTimes times_;
};

}  // namespace

bool ReadEncoderLog(const std::string& path,
                    const RunLogOptions& options,
                    std::vector<EncoderSample>* log,
                    std::vector<std::string>* warnings,
                    std::string* error) {
  log->clear();
  EncoderLogReader reader(options, log, warnings);
  return ScanCsvFile(path, LogCsvOptions(options), &reader, error);
}

bool ReadTrajectoryLog(const std::string& path,
                       const RunLogOptions& options,
                       std::vector<TrajectorySample>* trajectory,
                       std::vector<std::string>* warnings,
                       std::string* error) {
  trajectory->clear();
  TrajectoryLogReader reader(trajectory, warnings);
  return ScanCsvFile(path, LogCsvOptions(options), &reader, error);
}

}  // namespace odocal::internal
