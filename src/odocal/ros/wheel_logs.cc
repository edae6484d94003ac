#include "odocal/ros/wheel_logs.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/io/run_logs.h"
#include "odocal/util/time_span.h"

namespace odocal::internal {
namespace {

double SecondsSince(int64_t t_ns, int64_t t0_ns) {
  return SpanSeconds(t0_ns, t_ns);
}

bool AddWithoutOverflow(int64_t a, int64_t b, int64_t* sum) {
  return !__builtin_add_overflow(a, b, sum);
}

// Counts of one sample, rounded; false when beyond +-2^62 (or not finite).
bool RoundCounts(double left,
                 double right,
                 size_t index,
                 EncoderSample* sample,
                 std::string* error) {
  constexpr double kMaxCounts = 4.6e18;  // About 2^62.
  if (!(std::abs(left) < kMaxCounts) || !(std::abs(right) < kMaxCounts)) {
    if (error != nullptr) {
      *error = "wheel reading " + std::to_string(index) +
               ": the wheel travel is beyond the range of int64 counts";
    }
    return false;
  }
  sample->left_ticks = std::llround(left);
  sample->right_ticks = std::llround(right);
  return true;
}

}  // namespace

template <typename Reading>
int SortByStamp(std::vector<Reading>* readings) {
  std::stable_sort(
      readings->begin(),
      readings->end(),
      [](const Reading& a, const Reading& b) { return a.t_ns < b.t_ns; });
  const auto last = std::unique(
      readings->begin(),
      readings->end(),
      [](const Reading& a, const Reading& b) { return a.t_ns == b.t_ns; });
  const int dropped = int(readings->end() - last);
  readings->erase(last, readings->end());
  return dropped;
}

template int SortByStamp<WheelReading>(std::vector<WheelReading>*);
template int SortByStamp<StampedPose>(std::vector<StampedPose>*);
template int SortByStamp<StampedRate>(std::vector<StampedRate>*);

bool CountsFromAngles(const std::vector<WheelReading>& readings,
                      double counts_per_rev,
                      int64_t t0_ns,
                      std::vector<EncoderSample>* log,
                      std::string* error) {
  log->clear();
  log->reserve(readings.size());
  const double rad_per_count = RadiansPerCount(counts_per_rev);
  for (size_t i = 0; i < readings.size(); ++i) {
    EncoderSample sample;
    sample.t_s = SecondsSince(readings[i].t_ns, t0_ns);
    if (!RoundCounts(
            (readings[i].left_rad - readings[0].left_rad) / rad_per_count,
            (readings[i].right_rad - readings[0].right_rad) / rad_per_count,
            i,
            &sample,
            error)) {
      return false;
    }
    log->push_back(sample);
  }
  return true;
}

bool CountsFromTicks(const std::vector<WheelReading>& readings,
                     int counter_bits,
                     int64_t t0_ns,
                     std::vector<EncoderSample>* log,
                     std::string* error) {
  log->clear();
  log->reserve(readings.size());
  int64_t left = 0, right = 0;
  for (size_t i = 0; i < readings.size(); ++i) {
    if (i > 0) {
      const WheelReading& a = readings[i - 1];
      const WheelReading& b = readings[i];
      int64_t delta_left = 0, delta_right = 0;
      bool ok = true;
      if (counter_bits > 0) {
        delta_left =
            UnwrapCounterDelta(a.left_ticks, b.left_ticks, counter_bits);
        delta_right =
            UnwrapCounterDelta(a.right_ticks, b.right_ticks, counter_bits);
      } else {
        ok =
            !__builtin_sub_overflow(b.left_ticks, a.left_ticks, &delta_left) &&
            !__builtin_sub_overflow(b.right_ticks, a.right_ticks, &delta_right);
      }
      if (!ok || !AddWithoutOverflow(left, delta_left, &left) ||
          !AddWithoutOverflow(right, delta_right, &right)) {
        if (error != nullptr) {
          *error = "wheel reading " + std::to_string(i) +
                   ": tick difference beyond int64 (set wheels.counter_bits "
                   "for a wrapping counter)";
        }
        return false;
      }
    }
    log->push_back({SecondsSince(readings[i].t_ns, t0_ns), left, right});
  }
  return true;
}

bool CountsFromOdometry(const std::vector<StampedPose>& poses,
                        const RobotParams& robot,
                        int64_t t0_ns,
                        std::vector<EncoderSample>* log,
                        std::string* error) {
  log->clear();
  log->reserve(poses.size());
  const WheelScales<double> scales = WheelScalesOf<double>(robot);
  double left = 0.0, right = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) {
      const Pose2& a = poses[i - 1].T_w_b;
      const Pose2& b = poses[i].T_w_b;
      const double dtheta = NormalizeAngle(b.yaw_rad - a.yaw_rad);
      const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
      const double chord = std::hypot(dx, dy);
      const double u = 0.5 * dtheta;
      const double sinc = Sinc(u);  // The forward template's.
      const double heading = a.yaw_rad + u;
      const double along = dx * std::cos(heading) + dy * std::sin(heading);
      const double ds = (along < 0.0 ? -chord : chord) / sinc;
      const WheelArcs<double> arcs =
          WheelArcsOf(ds, dtheta, scales.wheelbase_m);
      left += arcs.left_m / scales.left_m_per_count;
      right += arcs.right_m / scales.right_m_per_count;
    }
    EncoderSample sample;
    sample.t_s = SecondsSince(poses[i].t_ns, t0_ns);
    if (!RoundCounts(left, right, i, &sample, error)) return false;
    log->push_back(sample);
  }
  return true;
}

}  // namespace odocal::internal
