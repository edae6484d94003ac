// Per-sample encoder count increments of a log, as the residuals integrate
// them, and an exact compression of runs of proportional increments.
//
// Units & frames: encoder counts (exact integers held as double, fractional
// only where a segment boundary falls between two samples), seconds.
//
// Compression: consecutive samples whose increments are proportional,
//   l_i * r_j == l_j * r_i   (same sign of travel, or one of them zero),
// drive the same curvature kappa = (k_R r - k_L l) / (b (k_R r + k_L l) / 2)
// for ANY wheel scales k_L, k_R and wheelbase b. Two consecutive arcs of the
// same curvature are one arc of the summed length, so replacing them by their
// sum changes no integrated pose (up to rounding, ~1e-16 relative). Commanded
// squares (straights l = r, turns l = -r) compress from hundreds of samples
// to one increment per segment.
#ifndef ODOCAL_CORE_COUNT_INCREMENTS_H_
#define ODOCAL_CORE_COUNT_INCREMENTS_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// The increments between consecutive samples of 'log' (log.size() - 1 of
// them; none for fewer than two samples).
inline std::vector<CountIncrement> IncrementsFromLog(
    const std::vector<EncoderSample>& log) {
  std::vector<CountIncrement> increments;
  if (log.size() < 2) return increments;
  increments.reserve(log.size() - 1);
  for (size_t i = 1; i < log.size(); ++i) {
    increments.push_back({double(log[i].left_ticks - log[i - 1].left_ticks),
                          double(log[i].right_ticks - log[i - 1].right_ticks)});
  }
  return increments;
}

// True when a and b drive the same curvature for every set of wheel scales:
// their count vectors are parallel and point the same way, or one of them is
// zero. Counts are integers below 2^26 per sample in any sane log, so the
// products are exact in double; larger values fall back to "not mergeable",
// which is always correct.
inline bool SameCurvature(const CountIncrement& a, const CountIncrement& b) {
  constexpr double kExactLimit = 67108864.0;  // 2^26.
  if (a.left == 0.0 && a.right == 0.0) return true;
  if (b.left == 0.0 && b.right == 0.0) return true;
  // Unequal products are never parallel when they are exact, and "not
  // mergeable" when they are not: the cheap test first (most samples of a
  // jittered log end here).
  if (a.left * b.right != a.right * b.left) return false;
  if (std::abs(a.left) >= kExactLimit || std::abs(a.right) >= kExactLimit ||
      std::abs(b.left) >= kExactLimit || std::abs(b.right) >= kExactLimit) {
    return false;
  }
  if (a.left != std::floor(a.left) || a.right != std::floor(a.right) ||
      b.left != std::floor(b.left) || b.right != std::floor(b.right)) {
    return false;  // Fractional (interpolated) counts: not provably exact.
  }
  // Parallel; same direction when the dot product is positive.
  return a.left * b.left + a.right * b.right > 0.0;
}

// Replaces every maximal run of same-curvature increments by its sum. The
// integrated pose is unchanged for every parameter value (see the file
// comment); zero increments disappear. In place: no second vector.
inline std::vector<CountIncrement> MergeProportionalIncrements(
    std::vector<CountIncrement> increments) {
  size_t merged = 0;  // increments[0, merged) is the merged prefix.
  for (const CountIncrement& inc : increments) {
    if (inc.left == 0.0 && inc.right == 0.0) continue;
    if (merged > 0 && SameCurvature(increments[merged - 1], inc)) {
      increments[merged - 1].left += inc.left;
      increments[merged - 1].right += inc.right;
    } else {
      increments[merged++] = inc;
    }
  }
  increments.resize(merged);
  // A commanded square keeps a few increments of hundreds of samples.
  if (increments.capacity() > 2 * merged) increments.shrink_to_fit();
  return increments;
}

// Whether the count vectors (left, right) and (dl, dr), neither zero, are
// parallel and point the same way: l dr == r dl and l dl + r dr > 0, exact
// in integers. Products unequal in their low 64 bits (wrapped) are unequal
// (a jittered log's samples are almost never parallel); below 2^30 in
// magnitude every product and the dot product are exact in int64, beyond
// it in 128 bits.
inline bool SameDirectionCounts(int64_t left,
                                int64_t right,
                                int64_t dl,
                                int64_t dr) {
  if (uint64_t(left) * uint64_t(dr) != uint64_t(right) * uint64_t(dl)) {
    return false;
  }
  constexpr uint64_t kSmall = uint64_t{1}
                              << 30;  // |x| < 2^30: x + 2^30 < 2^31.
  if (((uint64_t(left) + kSmall) | (uint64_t(right) + kSmall) |
       (uint64_t(dl) + kSmall) | (uint64_t(dr) + kSmall)) < 2 * kSmall) {
    return left * dl + right * dr > 0;  // |each product| <= 2^60.
  }
  return __int128{left} * dr == __int128{right} * dl &&
         __int128{left} * dl + __int128{right} * dr > 0;
}

// Calls 'step(increment)' for the increments of 'log' with every maximal run
// of same-curvature increments summed, as MergeProportionalIncrements does,
// in one pass over the samples and without storing them: the integrated pose
// is that of the per-sample increments (see the file comment). Zero
// increments disappear. The test is exact in integers: l_a r_b == r_a l_b
// and a positive dot product (SameDirectionCounts); a difference or a sum
// beyond int64 is stepped on its own (as a double).
template <typename Step>
void ForEachMergedIncrement(const std::vector<EncoderSample>& log, Step step) {
  int64_t left = 0;  // The pending arc, in counts.
  int64_t right = 0;
  const auto flush = [&] {
    if (left != 0 || right != 0)
      step(CountIncrement{double(left), double(right)});
  };
  // Read once: 'step' may store (a vector's push_back) where the compiler
  // cannot rule out the log's own size.
  const EncoderSample* const samples = log.data();
  const size_t num_samples = log.size();
  for (size_t i = 1; i < num_samples; ++i) {
    const EncoderSample& previous = samples[i - 1];
    const EncoderSample& current = samples[i];
    int64_t dl = 0;
    int64_t dr = 0;
    if (__builtin_sub_overflow(current.left_ticks, previous.left_ticks, &dl) ||
        __builtin_sub_overflow(
            current.right_ticks, previous.right_ticks, &dr)) {
      flush();
      left = right = 0;
      step(CountIncrement{
          double(current.left_ticks) - double(previous.left_ticks),
          double(current.right_ticks) - double(previous.right_ticks)});
      continue;
    }
    const bool parallel = (left == 0 && right == 0) || (dl == 0 && dr == 0) ||
                          SameDirectionCounts(left, right, dl, dr);
    int64_t sum_left = 0;
    int64_t sum_right = 0;
    if (parallel && !__builtin_add_overflow(left, dl, &sum_left) &&
        !__builtin_add_overflow(right, dr, &sum_right)) {
      left = sum_left;
      right = sum_right;
    } else {
      flush();
      left = dl;
      right = dr;
    }
  }
  flush();
}

// The cumulative counts of 'log' at time t_s, linear between samples, clamped
// to the first and last sample. 'log' must be sorted by time and non-empty.
inline CountIncrement CountsAt(const std::vector<EncoderSample>& log,
                               double t_s,
                               size_t* hint) {
  size_t i = *hint;
  while (i + 1 < log.size() && log[i + 1].t_s <= t_s) ++i;
  *hint = i;
  if (i + 1 >= log.size() || log[i].t_s >= t_s) {
    return {double(log[i].left_ticks), double(log[i].right_ticks)};
  }
  const double f = (t_s - log[i].t_s) / (log[i + 1].t_s - log[i].t_s);
  return {double(log[i].left_ticks) +
              f * double(log[i + 1].left_ticks - log[i].left_ticks),
          double(log[i].right_ticks) +
              f * double(log[i + 1].right_ticks - log[i].right_ticks)};
}

// The increments of 'log' between times t0_s < t1_s: the samples strictly
// inside, plus partial first and last increments when t0_s or t1_s falls
// between samples (counts interpolated linearly in time, i.e. each wheel turns
// at a constant rate inside a sample).
inline std::vector<CountIncrement> IncrementsBetween(
    const std::vector<EncoderSample>& log, double t0_s, double t1_s) {
  std::vector<CountIncrement> increments;
  if (log.size() < 2 || !(t1_s > t0_s)) return increments;
  size_t hint = 0;
  CountIncrement previous = CountsAt(log, t0_s, &hint);
  for (size_t i = hint + 1; i < log.size() && log[i].t_s < t1_s; ++i) {
    if (log[i].t_s <= t0_s) continue;
    const CountIncrement counts{double(log[i].left_ticks),
                                double(log[i].right_ticks)};
    increments.push_back(
        {counts.left - previous.left, counts.right - previous.right});
    previous = counts;
  }
  size_t end_hint = hint;
  const CountIncrement last = CountsAt(log, t1_s, &end_hint);
  if (last.left != previous.left || last.right != previous.right) {
    increments.push_back(
        {last.left - previous.left, last.right - previous.right});
  }
  return increments;
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_COUNT_INCREMENTS_H_
