// The per-row checks of the run logs (io/run_logs.cc), inline for the row
// loops: strictly increasing times and the unwrapped cumulative counts of
// an encoder log, with their error messages out of line.
#ifndef ODOCAL_IO_RUN_LOG_ROWS_H_
#define ODOCAL_IO_RUN_LOG_ROWS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/files.h"
#include "odocal/io/csv.h"
#include "odocal/types.h"

namespace odocal::internal {

// Strictly increasing sample times and at least two samples, checked as the
// rows arrive; the errors are reported after every row was read
// (RowTimes::Check), as when the times were checked after the rows.
class RowTimes {
 public:
  void Add(const CsvTable& table, int line, double t_s) {
    if (rows_ > 0 && !(t_s > last_t_s_) && error_.empty()) {
      KeepError(table, line, t_s);
    }
    last_t_s_ = t_s;
    ++rows_;
  }

  bool Check(const CsvTable& table, std::string* error) const {
    if (rows_ < 2) {
      *error = table.file + ":" + std::to_string(rows_ + 2) +
               ": t_s: " + std::to_string(rows_) +
               " samples, a log needs at least 2";
      return false;
    }
    if (!error_.empty()) *error = error_;
    return error_.empty();
  }

 private:
  // Out of line: Add is inlined into the row loops.
  __attribute__((noinline)) void KeepError(const CsvTable& table,
                                           int line,
                                           double t_s) {
    error_ = CsvLocation(table, line) + "t_s: time does not increase (" +
             FormatDouble(t_s) + " after " + FormatDouble(last_t_s_) + ")";
  }

  size_t rows_ = 0;
  double last_t_s_ = 0.0;
  std::string error_;  // The first time that does not increase.
};

// UnwrapCounterDelta (io/run_logs.h), inline for AppendCounts.
inline int64_t UnwrapDelta(int64_t previous,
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

// "<file>:<line>: left_ticks/right_ticks: <what>", out of line: AppendCounts
// is inlined into the row loops.
inline __attribute__((noinline)) bool CountError(const CsvTable& table,
                                                 int line,
                                                 const char* what,
                                                 std::string* error) {
  *error = CsvLocation(table, line) + "left_ticks/right_ticks: " + what;
  return false;
}

// Appends the cumulative sample of raw counts (left, right) to '*log'.
inline bool AppendCounts(const CsvTable& table,
                         int line,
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
      delta_left = UnwrapDelta(*raw_left, left, counter_bits);
      delta_right = UnwrapDelta(*raw_right, right, counter_bits);
    } else if (__builtin_sub_overflow(left, *raw_left, &delta_left) ||
               __builtin_sub_overflow(right, *raw_right, &delta_right)) {
      return CountError(
          table, line, "count jumps beyond the int64 range", error);
    }
    if (__builtin_add_overflow(
            last.left_ticks, delta_left, &sample.left_ticks) ||
        __builtin_add_overflow(
            last.right_ticks, delta_right, &sample.right_ticks)) {
      return CountError(table, line, "unwrapped count overflows int64", error);
    }
  }
  *raw_left = left;
  *raw_right = right;
  log->push_back(sample);
  return true;
}

}  // namespace odocal::internal

#endif  // ODOCAL_IO_RUN_LOG_ROWS_H_
