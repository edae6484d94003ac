// Encoder and ground-truth logs of a run; see io/run_logs.h.
#include "odocal/io/run_logs.h"

#include <algorithm>
#include <cmath>

#include "odocal/files.h"
#include "odocal/io/csv.h"

namespace odocal::internal {
namespace {

// Checks t_s (finite, strictly increasing) and that there are >= 2 rows.
bool CheckTimes(const CsvTable& table,
                const std::vector<double>& times,
                std::string* error) {
  if (table.rows.size() < 2) {
    *error = table.file + ":" + std::to_string(table.rows.size() + 2) +
             ": t_s: " + std::to_string(table.rows.size()) +
             " samples, a log needs at least 2";
    return false;
  }
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      *error = CsvLocation(table, table.rows[i]) +
               "t_s: time does not increase (" + FormatDouble(times[i]) +
               " after " + FormatDouble(times[i - 1]) + ")";
      return false;
    }
  }
  return true;
}

// Reads the CSV at 'path' and finds the columns 'known' by name (-1: absent).
// Unknown columns give one warning.
bool ReadLogTable(const std::string& path,
                  const RunLogOptions& options,
                  const std::vector<std::string>& known,
                  CsvTable* table,
                  std::vector<int>* columns,
                  std::vector<std::string>* warnings,
                  std::string* error) {
  if (!ReadCsvFile(path, CsvOptions{}, table, error)) return false;
  table->show_excerpts = options.show_excerpts;
  std::vector<std::string> unknown;
  if (!FindCsvColumns(*table, known, columns, &unknown, error)) return false;
  if (!unknown.empty() && warnings != nullptr) {
    warnings->push_back(UnknownColumnsWarning(*table, unknown));
  }
  return true;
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
                    const CsvRow& row,
                    int column,
                    double counts_per_rev,
                    int64_t* count,
                    std::string* error) {
  const std::string& name = table.header[static_cast<size_t>(column)];
  if (counts_per_rev <= 0.0) {
    return CsvInt64(table, row, column, name, count, error);
  }
  double angle_rad = 0.0;
  if (!CsvFiniteDouble(table, row, column, name, &angle_rad, error)) {
    return false;
  }
  const double ticks = std::round(angle_rad / (2.0 * M_PI) * counts_per_rev);
  // 2^63 and beyond do not fit in int64.
  if (!(std::fabs(ticks) < 9.2e18)) {
    *error = CsvLocation(table, row) + name +
             ": out of range once converted to counts (" +
             CsvExcerpt(table, row.fields[static_cast<size_t>(column)]) +
             " rad at counts_per_rev " + FormatDouble(counts_per_rev) + ")";
    return false;
  }
  *count = static_cast<int64_t>(ticks);
  return true;
}

// Appends the cumulative sample of raw counts (left, right) to '*log'.
bool AppendCounts(const CsvTable& table,
                  const CsvRow& row,
                  int counter_bits,
                  int64_t left,
                  int64_t right,
                  int64_t* raw_left,
                  int64_t* raw_right,
                  EncoderSample sample,
                  std::vector<EncoderSample>* log,
                  std::string* error) {
  if (log->empty()) {
    sample.left_ticks = left;
    sample.right_ticks = right;
  } else {
    const EncoderSample& last = log->back();
    int64_t delta_left = 0;
    int64_t delta_right = 0;
    if (counter_bits > 0) {
      delta_left = UnwrapCounterDelta(*raw_left, left, counter_bits);
      delta_right = UnwrapCounterDelta(*raw_right, right, counter_bits);
    } else if (__builtin_sub_overflow(left, *raw_left, &delta_left) ||
               __builtin_sub_overflow(right, *raw_right, &delta_right)) {
      *error = CsvLocation(table, row) +
               "left_ticks/right_ticks: count jumps beyond the int64 range";
      return false;
    }
    if (__builtin_add_overflow(
            last.left_ticks, delta_left, &sample.left_ticks) ||
        __builtin_add_overflow(
            last.right_ticks, delta_right, &sample.right_ticks)) {
      *error = CsvLocation(table, row) +
               "left_ticks/right_ticks: unwrapped count overflows int64";
      return false;
    }
  }
  *raw_left = left;
  *raw_right = right;
  log->push_back(sample);
  return true;
}

}  // namespace

int64_t UnwrapCounterDelta(int64_t previous,
                           int64_t current,
                           int counter_bits) {
  const uint64_t raw =
      static_cast<uint64_t>(current) - static_cast<uint64_t>(previous);
  if (counter_bits >= 64) return static_cast<int64_t>(raw);
  const uint64_t mask = (uint64_t{1} << counter_bits) - 1;
  const int64_t half = int64_t{1} << (counter_bits - 1);
  const int64_t delta = static_cast<int64_t>(raw & mask);  // [0, 2^bits).
  return delta >= half ? (delta - half) - half : delta;
}

bool ReadEncoderLog(const std::string& path,
                    const RunLogOptions& options,
                    std::vector<EncoderSample>* log,
                    std::vector<std::string>* warnings,
                    std::string* error) {
  CsvTable table;
  std::vector<int> found;
  EncoderColumns columns;
  if (!ReadLogTable(
          path,
          options,
          {"t_s", "left_ticks", "right_ticks", "left_rad", "right_rad"},
          &table,
          &found,
          warnings,
          error) ||
      !FindEncoderColumns(table, found, &columns, error)) {
    return false;
  }
  if (columns.radians && !(options.counts_per_rev > 0.0)) {
    *error = path + ": left_rad/right_rad: wheel angles need counts_per_rev";
    return false;
  }
  const double counts_per_rev = columns.radians ? options.counts_per_rev : 0.0;
  // Angles do not wrap.
  const int counter_bits = columns.radians ? 0 : options.counter_bits;
  log->clear();
  log->reserve(table.rows.size());
  std::vector<double> times;
  times.reserve(table.rows.size());
  int64_t raw_left = 0;
  int64_t raw_right = 0;
  for (const CsvRow& row : table.rows) {
    EncoderSample sample;
    int64_t left = 0;
    int64_t right = 0;
    if (!CsvFiniteDouble(table, row, columns.t_s, "t_s", &sample.t_s, error) ||
        !ReadWheelCount(
            table, row, columns.left, counts_per_rev, &left, error) ||
        !ReadWheelCount(
            table, row, columns.right, counts_per_rev, &right, error) ||
        !AppendCounts(table,
                      row,
                      counter_bits,
                      left,
                      right,
                      &raw_left,
                      &raw_right,
                      sample,
                      log,
                      error)) {
      return false;
    }
    times.push_back(sample.t_s);
  }
  return CheckTimes(table, times, error);
}

bool ReadTrajectoryLog(const std::string& path,
                       const RunLogOptions& options,
                       std::vector<TrajectorySample>* trajectory,
                       std::vector<std::string>* warnings,
                       std::string* error) {
  const std::vector<std::string> names = {"t_s", "x_m", "y_m", "yaw_rad"};
  CsvTable table;
  std::vector<int> c;
  if (!ReadLogTable(path, options, names, &table, &c, warnings, error)) {
    return false;
  }
  if (std::find(c.begin(), c.end(), -1) != c.end()) {
    *error = CsvHeaderMismatch(table, names) + " (columns in any order)";
    return false;
  }
  trajectory->clear();
  trajectory->reserve(table.rows.size());
  std::vector<double> times;
  times.reserve(table.rows.size());
  for (const CsvRow& row : table.rows) {
    TrajectorySample sample;
    if (!CsvFiniteDouble(table, row, c[0], "t_s", &sample.t_s, error) ||
        !CsvFiniteDouble(table, row, c[1], "x_m", &sample.T_o_b.x_m, error) ||
        !CsvFiniteDouble(table, row, c[2], "y_m", &sample.T_o_b.y_m, error) ||
        !CsvFiniteDouble(
            table, row, c[3], "yaw_rad", &sample.T_o_b.yaw_rad, error)) {
      return false;
    }
    times.push_back(sample.t_s);
    trajectory->push_back(sample);
  }
  return CheckTimes(table, times, error);
}

}  // namespace odocal::internal
