// The counts a controller commands for a UMBmark square (CONVENTIONS §7).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/odometry.h"
#include "odocal/util/fail.h"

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
  const internal::WheelArcs<double> turn =
      internal::WheelArcsOf(0.0, turn_rad, wheelbase_m);
  std::vector<Segment> segments;
  for (int side = 0; side < 4; ++side) {
    segments.push_back({side_m, side_m});
    segments.push_back({turn.left_m, turn.right_m});
  }
  return segments;
}

// Samples of one segment: its duration at the commanded wheel speed over
// the sample period (CONVENTIONS §7), at least one. A double, so that a huge
// side is counted, not overflowed.
double SegmentSamples(const Segment& segment, double speed_mps, double dt_s) {
  const double duration_s =
      std::max(std::abs(segment.arc_left_m), std::abs(segment.arc_right_m)) /
      speed_mps;
  return std::max(1.0, std::ceil(duration_s / dt_s - 1e-9));
}

bool Fail(std::string* error, const std::string& message) {
  return internal::Fail(error, "commanded square: " + message);
}

}  // namespace

bool CommandedSquareCounts(const RobotParams& controller,
                           double side_m,
                           Direction direction,
                           double speed_mps,
                           double dt_s,
                           std::vector<EncoderSample>* counts,
                           std::string* error) {
  CHECK(counts != nullptr) << "CommandedSquareCounts: null output";
  std::string robot_error;
  if (!controller.IsValid(&robot_error)) return Fail(error, robot_error);
  if (direction != Direction::kCw && direction != Direction::kCcw) {
    return Fail(error, "the direction must be cw or ccw");
  }
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(side_m) || !positive(speed_mps) || !positive(dt_s)) {
    return Fail(error, "side_m, speed_mps and dt_s must be positive");
  }
  const std::vector<Segment> segments =
      SquareSegments(side_m, controller.wheelbase_m, direction);
  double total_samples = 1.0;
  for (const Segment& segment : segments) {
    total_samples += SegmentSamples(segment, speed_mps, dt_s);
  }
  if (!(total_samples <= double(kMaxCommandedSquareSamples))) {
    return Fail(error,
                "the square needs more than " +
                    std::to_string(kMaxCommandedSquareSamples) +
                    " samples (side_m / (speed_mps * dt_s) is too large)");
  }
  const internal::WheelScales<double> scales =
      internal::WheelScalesOf<double>(controller);

  std::vector<EncoderSample> log = {EncoderSample{}};
  log.reserve(static_cast<size_t>(total_samples));
  double target_left = 0.0;
  double target_right = 0.0;
  int64_t prev_left = 0;
  int64_t prev_right = 0;
  int64_t sample = 0;
  for (const Segment& segment : segments) {
    target_left += segment.arc_left_m / scales.left_m_per_count;
    target_right += segment.arc_right_m / scales.right_m_per_count;
    const int64_t end_left = std::llround(target_left);
    const int64_t end_right = std::llround(target_right);
    const int64_t num_samples =
        static_cast<int64_t>(SegmentSamples(segment, speed_mps, dt_s));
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
  *counts = std::move(log);
  return true;
}

}  // namespace odocal
