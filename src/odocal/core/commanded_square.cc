// The counts a controller commands for a UMBmark square (CONVENTIONS §7).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "glog/logging.h"
#include "odocal/odometry.h"

namespace odocal {
namespace {

// One commanded segment: the controller's wheel arcs, in metres.
struct Segment {
  double arc_left_m;
  double arc_right_m;
};

std::vector<Segment> SquareSegments(double side_m,
                                    double wheelbase_m,
                                    Direction direction) {
  const double turn_rad = direction == Direction::kCcw ? M_PI / 2 : -M_PI / 2;
  const double half_turn_arc_m = 0.5 * turn_rad * wheelbase_m;
  std::vector<Segment> segments;
  for (int side = 0; side < 4; ++side) {
    segments.push_back({side_m, side_m});
    segments.push_back({-half_turn_arc_m, half_turn_arc_m});
  }
  return segments;
}

}  // namespace

std::vector<EncoderSample> CommandedSquareCounts(const RobotParams& controller,
                                                 double side_m,
                                                 Direction direction,
                                                 double speed_mps,
                                                 double dt_s) {
  CHECK(direction == Direction::kCw || direction == Direction::kCcw)
      << "a square run needs a direction";
  CHECK_GT(speed_mps, 0.0);
  CHECK_GT(dt_s, 0.0);
  const double counts_per_m_left =
      controller.counts_per_rev / (M_PI * controller.wheel_diameter_left_m);
  const double counts_per_m_right =
      controller.counts_per_rev / (M_PI * controller.wheel_diameter_right_m);

  std::vector<EncoderSample> log = {EncoderSample{}};
  double target_left = 0.0;
  double target_right = 0.0;
  int64_t prev_left = 0;
  int64_t prev_right = 0;
  int64_t sample = 0;
  for (const Segment& segment :
       SquareSegments(side_m, controller.wheelbase_m, direction)) {
    target_left += segment.arc_left_m * counts_per_m_left;
    target_right += segment.arc_right_m * counts_per_m_right;
    const int64_t end_left = std::llround(target_left);
    const int64_t end_right = std::llround(target_right);
    const double duration_s =
        std::max(std::abs(segment.arc_left_m), std::abs(segment.arc_right_m)) /
        speed_mps;
    const int64_t num_samples = std::max<int64_t>(
        1, static_cast<int64_t>(std::ceil(duration_s / dt_s - 1e-9)));
    for (int64_t k = 1; k <= num_samples; ++k) {
      ++sample;
      const double fraction = double(k) / double(num_samples);
      log.push_back(
          {double(sample) * dt_s,
           prev_left + std::llround(double(end_left - prev_left) * fraction),
           prev_right +
               std::llround(double(end_right - prev_right) * fraction)});
    }
    prev_left = end_left;
    prev_right = end_right;
  }
  return log;
}

}  // namespace odocal
