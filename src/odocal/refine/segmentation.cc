#include "odocal/refine/segmentation.h"

#include <algorithm>
#include <cmath>

#include "odocal/core/normalize_angle.h"

namespace odocal::internal {
namespace {

// How far before or past the limit a segment may end to find a low-speed
// sample, as a fraction of the distance limit.
constexpr double kLookAheadFraction = 0.25;
// A tail shorter than this fraction of the distance limit joins the segment
// before it.
constexpr double kMinTailFraction = 0.5;

double Step_m(const std::vector<TrajectorySample>& gt, size_t i) {
  return std::hypot(gt[i].T_w_b.x_m - gt[i - 1].T_w_b.x_m,
                    gt[i].T_w_b.y_m - gt[i - 1].T_w_b.y_m);
}

// Index of the sample to end a segment at, given that the limit is reached
// at 'i': within 'window_m' of travel before or after i (and after 'start'),
// the sample at rest nearest to i, else the slowest one.
size_t LowSpeedSample(const std::vector<double>& travelled_m,
                      const std::vector<double>& speeds,
                      size_t start,
                      size_t i,
                      double window_m) {
  size_t lo = i, hi = i;
  while (lo > start + 1 && travelled_m[i] - travelled_m[lo - 1] <= window_m) {
    --lo;
  }
  while (hi + 1 < speeds.size() &&
         travelled_m[hi + 1] - travelled_m[i] <= window_m) {
    ++hi;
  }
  size_t nearest_rest = speeds.size(), slowest = i;
  double rest_distance_m = 0.0;
  for (size_t j = lo; j <= hi; ++j) {
    const double distance_m = std::abs(travelled_m[j] - travelled_m[i]);
    if (speeds[j] < kRestSpeed_m_per_s &&
        (nearest_rest == speeds.size() || distance_m < rest_distance_m)) {
      nearest_rest = j;
      rest_distance_m = distance_m;
    }
    if (speeds[j] < speeds[slowest]) slowest = j;
  }
  return nearest_rest < speeds.size() ? nearest_rest : slowest;
}

}  // namespace

std::vector<double> GroundTruthSpeeds(const std::vector<TrajectorySample>& gt) {
  std::vector<double> speeds(gt.size(), 0.0);
  for (size_t i = 0; i < gt.size(); ++i) {
    size_t lo = i, hi = i;
    while (lo > 0 && gt[i].t_s - gt[lo - 1].t_s <= kSpeedHalfWindow_s) --lo;
    while (hi + 1 < gt.size() &&
           gt[hi + 1].t_s - gt[i].t_s <= kSpeedHalfWindow_s) {
      ++hi;
    }
    if (hi == lo) {  // Samples further apart than the window.
      lo = i > 0 ? i - 1 : i;
      hi = i + 1 < gt.size() ? i + 1 : i;
    }
    const double dt_s = gt[hi].t_s - gt[lo].t_s;
    if (hi > lo && dt_s > 0.0) {
      speeds[i] = std::hypot(gt[hi].T_w_b.x_m - gt[lo].T_w_b.x_m,
                             gt[hi].T_w_b.y_m - gt[lo].T_w_b.y_m) /
                  dt_s;
    }
  }
  return speeds;
}

std::vector<std::pair<size_t, size_t>> SegmentBounds(
    const std::vector<TrajectorySample>& gt,
    const SegmentationOptions& segmentation) {
  std::vector<std::pair<size_t, size_t>> bounds;
  if (gt.size() < 2) return bounds;
  const size_t last = gt.size() - 1;
  if (!std::isfinite(segmentation.max_distance_m) &&
      !std::isfinite(segmentation.max_turn_rad)) {
    bounds.push_back({0, last});
    return bounds;
  }
  // Distance travelled up to each sample.
  std::vector<double> travelled_m(gt.size(), 0.0);
  for (size_t i = 1; i < gt.size(); ++i) {
    travelled_m[i] = travelled_m[i - 1] + Step_m(gt, i);
  }
  const std::vector<double> speeds = GroundTruthSpeeds(gt);
  const double limit_m = segmentation.max_distance_m;
  const double look_ahead_m =
      std::isfinite(limit_m) ? kLookAheadFraction * limit_m : 0.0;
  const double min_tail_m =
      std::isfinite(limit_m) ? kMinTailFraction * limit_m : 0.0;
  size_t start = 0;
  double distance_m = 0.0, turn_rad = 0.0;
  for (size_t i = 1; i < last; ++i) {
    distance_m += Step_m(gt, i);
    turn_rad +=
        std::abs(NormalizeAngle(gt[i].T_w_b.yaw_rad - gt[i - 1].T_w_b.yaw_rad));
    if (distance_m < limit_m && turn_rad < segmentation.max_turn_rad) continue;
    const size_t end =
        LowSpeedSample(travelled_m, speeds, start, i, look_ahead_m);
    if (end >= last || travelled_m[last] - travelled_m[end] < min_tail_m) {
      break;
    }
    bounds.push_back({start, end});
    start = end;
    i = end;
    distance_m = 0.0;
    turn_rad = 0.0;
  }
  bounds.push_back({start, last});
  return bounds;
}

}  // namespace odocal::internal
