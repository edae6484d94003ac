// Encoder and ground-truth logs of a run; see io/run_logs.h.
#include "odocal/io/run_logs.h"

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
                    int counter_bits,
                    std::vector<EncoderSample>* log,
                    std::string* error) {
  CsvTable table;
  if (!ReadCsvFile(path, CsvOptions{}, &table, error) ||
      !CheckCsvHeader(table, {"t_s", "left_ticks", "right_ticks"}, error)) {
    return false;
  }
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
    if (!CsvFiniteDouble(table, row, 0, "t_s", &sample.t_s, error) ||
        !CsvInt64(table, row, 1, "left_ticks", &left, error) ||
        !CsvInt64(table, row, 2, "right_ticks", &right, error)) {
      return false;
    }
    if (log->empty()) {
      sample.left_ticks = left;
      sample.right_ticks = right;
    } else {
      const EncoderSample& last = log->back();
      int64_t delta_left = 0;
      int64_t delta_right = 0;
      if (counter_bits > 0) {
        delta_left = UnwrapCounterDelta(raw_left, left, counter_bits);
        delta_right = UnwrapCounterDelta(raw_right, right, counter_bits);
      } else if (__builtin_sub_overflow(left, raw_left, &delta_left) ||
                 __builtin_sub_overflow(right, raw_right, &delta_right)) {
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
    raw_left = left;
    raw_right = right;
    times.push_back(sample.t_s);
    log->push_back(sample);
  }
  return CheckTimes(table, times, error);
}

bool ReadTrajectoryLog(const std::string& path,
                       std::vector<TrajectorySample>* trajectory,
                       std::string* error) {
  CsvTable table;
  if (!ReadCsvFile(path, CsvOptions{}, &table, error) ||
      !CheckCsvHeader(table, {"t_s", "x_m", "y_m", "yaw_rad"}, error)) {
    return false;
  }
  trajectory->clear();
  trajectory->reserve(table.rows.size());
  std::vector<double> times;
  times.reserve(table.rows.size());
  for (const CsvRow& row : table.rows) {
    TrajectorySample sample;
    if (!CsvFiniteDouble(table, row, 0, "t_s", &sample.t_s, error) ||
        !CsvFiniteDouble(table, row, 1, "x_m", &sample.T_o_b.x_m, error) ||
        !CsvFiniteDouble(table, row, 2, "y_m", &sample.T_o_b.y_m, error) ||
        !CsvFiniteDouble(
            table, row, 3, "yaw_rad", &sample.T_o_b.yaw_rad, error)) {
      return false;
    }
    times.push_back(sample.t_s);
    trajectory->push_back(sample);
  }
  return CheckTimes(table, times, error);
}

}  // namespace odocal::internal
