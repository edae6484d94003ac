#include "odocal/ros/motions.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <utility>

#include "odocal/core/normalize_angle.h"
#include "odocal/core/pose2.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/ros/clock_offset.h"
#include "odocal/util/fail.h"
#include "odocal/util/time_span.h"

namespace odocal::internal {
namespace {

std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[400];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// The sensor on its own clock (seconds since t0_ns) with its heading: the
// poses' yaw unwrapped step by step, or the gyro's rate integrated by the
// trapezoid rule (from 0 at the first reading).
struct SensorSeries {
  std::vector<int64_t> t_ns;
  YawSeries yaw;
  std::vector<Pose2> poses;  // Pose sensors only.
};

SensorSeries MakeSensorSeries(const MotionSensorReadings& sensor,
                              int64_t t0_ns) {
  SensorSeries out;
  const size_t n = sensor.gyro ? sensor.rates.size() : sensor.poses.size();
  for (size_t i = 0; i < n; ++i) {
    const int64_t t_ns =
        sensor.gyro ? sensor.rates[i].t_ns : sensor.poses[i].t_ns;
    const double t_s = SpanSeconds(t0_ns, t_ns);
    double yaw_rad = 0.0;
    if (sensor.gyro) {
      yaw_rad = i == 0 ? 0.0
                       : out.yaw.yaw_rad.back() +
                             0.5 *
                                 (sensor.rates[i - 1].yaw_rate_rad_s +
                                  sensor.rates[i].yaw_rate_rad_s) *
                                 (t_s - out.yaw.t_s.back());
    } else {
      const Pose2& pose = sensor.poses[i].T_w_b;
      out.poses.push_back(pose);
      yaw_rad = i == 0 ? pose.yaw_rad
                       : out.yaw.yaw_rad.back() +
                             NormalizeAngle(pose.yaw_rad -
                                            sensor.poses[i - 1].T_w_b.yaw_rad);
    }
    out.t_ns.push_back(t_ns);
    out.yaw.t_s.push_back(t_s);
    out.yaw.yaw_rad.push_back(yaw_rad);
  }
  return out;
}

// The median step between consecutive times, s.
double MedianPeriod(const std::vector<double>& t_s) {
  std::vector<double> steps;
  for (size_t i = 1; i < t_s.size(); ++i) steps.push_back(t_s[i] - t_s[i - 1]);
  if (steps.empty()) return 0.0;
  std::nth_element(
      steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

// The wheel log as rotations: each wheel's angle (rad) at any time inside
// the log, the counts interpolated linearly; the nominal robot's heading.
class WheelAngles {
 public:
  WheelAngles(const std::vector<EncoderSample>& log, const RobotParams& robot)
      : log_(log), rad_per_count_(RadiansPerCount(robot.counts_per_rev)) {}

  // Left and right angle at t_s (moving forward through the log).
  std::pair<double, double> At(double t_s) {
    Seek(t_s);
    const EncoderSample& a = log_[i_];
    const EncoderSample& b = log_[i_ + 1];
    const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
    return {rad_per_count_ * (double(a.left_ticks) +
                              f * double(b.left_ticks - a.left_ticks)),
            rad_per_count_ * (double(a.right_ticks) +
                              f * double(b.right_ticks - a.right_ticks))};
  }

  // True when a step of the log overlapping [from_s, to_s] is longer than
  // gap_s.
  bool HasGap(double from_s, double to_s, double gap_s) {
    Seek(from_s);
    for (size_t k = i_; k + 1 < log_.size() && log_[k].t_s < to_s; ++k) {
      if (log_[k + 1].t_s - log_[k].t_s > gap_s) return true;
    }
    return false;
  }

 private:
  void Seek(double t_s) {
    while (i_ > 0 && log_[i_].t_s > t_s) --i_;
    while (i_ + 2 < log_.size() && log_[i_ + 1].t_s <= t_s) ++i_;
  }

  const std::vector<EncoderSample>& log_;
  const double rad_per_count_;
  size_t i_ = 0;
};

// The wheel angles and the nominal robot's heading at the log's times.
WheelSeries MakeWheelSeries(const std::vector<EncoderSample>& log,
                            const RobotParams& robot) {
  const double rad_per_count = RadiansPerCount(robot.counts_per_rev);
  const double r_left_m = 0.5 * robot.wheel_diameter_left_m;
  const double r_right_m = 0.5 * robot.wheel_diameter_right_m;
  WheelSeries out;
  for (const EncoderSample& sample : log) {
    const double left_rad = rad_per_count * double(sample.left_ticks);
    const double right_rad = rad_per_count * double(sample.right_ticks);
    out.t_s.push_back(sample.t_s);
    out.left_rad.push_back(left_rad);
    out.right_rad.push_back(right_rad);
    out.nominal_yaw_rad.push_back(
        (r_right_m * right_rad - r_left_m * left_rad) / robot.wheelbase_m);
  }
  return out;
}

// Refuses a stream too slow for the intervals.
bool CheckRates(const ImportConfig& config,
                const MotionSensorReadings& sensor,
                double sensor_period_s,
                double wheel_period_s,
                std::string* error) {
  const int needed =
      sensor.gyro ? kMinGyroSamplesPerInterval : kMinPosesPerInterval;
  if (!(sensor_period_s > 0.0) ||
      sensor_period_s > config.interval_s / needed) {
    return Fail(
        error,
        sensor.key + ".topic: " + sensor.topic +
            Format(": a reading every %.3g s (the median step) is too slow "
                   "for intervals of %.3g s (experiment.interval_s): ",
                   sensor_period_s,
                   config.interval_s) +
            (sensor.gyro ? "the yaw rate is integrated over at least 20 "
                           "readings per interval"
                         : "an interval needs at least 2 poses"));
  }
  if (!(wheel_period_s > 0.0) || wheel_period_s > 0.5 * config.interval_s) {
    return Fail(error,
                "wheels.topic: " + config.wheels.topic +
                    Format(": a reading every %.3g s (the median step) is "
                           "too slow for intervals of %.3g s "
                           "(experiment.interval_s): the wheels are "
                           "interpolated at each end",
                           wheel_period_s,
                           config.interval_s));
  }
  return true;
}

// The sensor's clock offset: fixed by the config, or estimated from the
// yaw rates (reported).
bool FindClockOffset(const ImportConfig& config,
                     const MotionSensorReadings& sensor,
                     const WheelSeries& wheels,
                     const YawSeries& sensor_yaw,
                     ImportReport* report,
                     std::string* error) {
  const bool fixed = sensor.gyro ? config.gyro.clock_offset_fixed
                                 : config.truth.sensor.clock_offset_fixed;
  if (fixed) {
    report->clock_offset_s = sensor.gyro ? config.gyro.clock_offset_s
                                         : config.truth.sensor.clock_offset_s;
    return true;
  }
  ClockOffsetEstimate estimate;
  std::string reason;
  if (!EstimateClockOffset(
          wheels, sensor_yaw, kMaxEstimatedClockOffset_s, &estimate, &reason)) {
    return Fail(error,
                sensor.key + ".clock_offset_s: estimate: " + reason +
                    "; give the offset in seconds (the sensor's stamp minus "
                    "the wheels' of the same instant)");
  }
  report->clock_offset_estimated = true;
  report->clock_offset_s = estimate.clock_offset_s;
  report->clock_correlation = estimate.correlation;
  report->clock_fit = estimate.fit;
  return true;
}

// The sensor's motion from reading i to reading j, in its frame at i.
Pose2 SensorMotion(const SensorSeries& series, size_t i, size_t j) {
  const double yaw_rad = series.yaw.yaw_rad[j] - series.yaw.yaw_rad[i];
  if (series.poses.empty()) return {0.0, 0.0, yaw_rad};
  Pose2 motion =
      ToPose2(Between(ToPose2T(series.poses[i]), ToPose2T(series.poses[j])));
  motion.yaw_rad = yaw_rad;  // The unwrapped series', not the poses' own.
  return motion;
}

struct CutIntervals {
  std::vector<RelativeMotion> motions;
  int sensor_gaps = 0;
  int wheel_gaps = 0;
};

// Consecutive intervals from a sensor reading to the first one at least
// interval_s later, inside the wheel log, none across a gap.
CutIntervals Cut(const ImportConfig& config,
                 const std::vector<EncoderSample>& log,
                 const SensorSeries& series,
                 double clock_offset_s,
                 double sensor_gap_s,
                 double wheel_gap_s) {
  CutIntervals out;
  WheelAngles wheels(log, config.robot);
  const int64_t interval_ns = std::llround(config.interval_s * 1e9);
  const std::vector<double>& t_s = series.yaw.t_s;  // The sensor's clock.
  const size_t n = t_s.size();
  size_t i = 0;
  while (i < n && t_s[i] - clock_offset_s < log.front().t_s) ++i;
  while (i < n) {
    size_t j = i;
    bool gap = false;
    while (++j < n) {
      if (t_s[j] - t_s[j - 1] > sensor_gap_s) {
        gap = true;
        break;
      }
      if (series.t_ns[j] - series.t_ns[i] >= interval_ns) break;
    }
    if (j >= n) break;
    const double from_s = t_s[i] - clock_offset_s;
    const double to_s = t_s[j] - clock_offset_s;
    if (to_s > log.back().t_s) break;
    if (gap || wheels.HasGap(from_s, to_s, wheel_gap_s)) {
      ++(gap ? out.sensor_gaps : out.wheel_gaps);
      i = j;
      continue;
    }
    const auto [left0, right0] = wheels.At(from_s);
    const auto [left1, right1] = wheels.At(to_s);
    RelativeMotion motion;
    motion.t_s = from_s;
    motion.dt_s = to_s - from_s;
    motion.left_rad = left1 - left0;
    motion.right_rad = right1 - right0;
    motion.sensor_motion = SensorMotion(series, i, j);
    out.motions.push_back(motion);
    i = j;
  }
  return out;
}

// The report's one run: the intervals' span and the nominal robot's path.
ImportedRun SummaryRun(const RobotParams& robot,
                       const std::vector<RelativeMotion>& motions) {
  ImportedRun row;
  row.id = "run-01";
  row.start_s = motions.front().t_s;
  row.end_s = motions.back().t_s + motions.back().dt_s;
  row.samples = int(motions.size());
  for (const RelativeMotion& m : motions) {
    const double left_m = 0.5 * robot.wheel_diameter_left_m * m.left_rad;
    const double right_m = 0.5 * robot.wheel_diameter_right_m * m.right_rad;
    row.distance_m += std::abs(0.5 * (left_m + right_m));
    row.turn_rad += (right_m - left_m) / robot.wheelbase_m;
  }
  return row;
}

}  // namespace

bool AssembleMotions(const ImportConfig& config,
                     const std::vector<EncoderSample>& log,
                     int64_t t0_ns,
                     const MotionSensorReadings& sensor,
                     Dataset* dataset,
                     ImportReport* report,
                     std::string* error) {
  const SensorSeries series = MakeSensorSeries(sensor, t0_ns);
  std::vector<double> wheel_t_s;
  for (const EncoderSample& sample : log) wheel_t_s.push_back(sample.t_s);
  report->relative_motions = true;
  report->sensor = sensor.gyro ? "gyro" : "drifting odometry";
  report->sensor_period_s = MedianPeriod(series.yaw.t_s);
  report->wheel_period_s = MedianPeriod(wheel_t_s);
  if (!CheckRates(config,
                  sensor,
                  report->sensor_period_s,
                  report->wheel_period_s,
                  error) ||
      !FindClockOffset(config,
                       sensor,
                       MakeWheelSeries(log, config.robot),
                       series.yaw,
                       report,
                       error)) {
    return false;
  }
  CutIntervals cut = Cut(config,
                         log,
                         series,
                         report->clock_offset_s,
                         kGapPeriods * report->sensor_period_s,
                         kGapPeriods * report->wheel_period_s);
  if (cut.motions.empty()) {
    return Fail(error,
                sensor.key + ".topic: " + sensor.topic +
                    Format(": no interval of %.3g s found (%zu readings over "
                           "%.1f s; %d and %d intervals span a gap in the "
                           "sensor's and the wheels' stream; the wheels "
                           "cover %.1f s at clock offset %.3f s)",
                           config.interval_s,
                           series.yaw.t_s.size(),
                           series.yaw.t_s.back() - series.yaw.t_s.front(),
                           cut.sensor_gaps,
                           cut.wheel_gaps,
                           log.back().t_s - log.front().t_s,
                           report->clock_offset_s));
  }
  report->intervals = int(cut.motions.size());
  report->skipped_sensor_gaps = cut.sensor_gaps;
  report->skipped_wheel_gaps = cut.wheel_gaps;
  if (cut.sensor_gaps + cut.wheel_gaps > 0) {
    report->warnings.push_back(
        Format("%d intervals skipped: they span a gap in ",
               cut.sensor_gaps + cut.wheel_gaps) +
        sensor.topic + Format(" (%d) or ", cut.sensor_gaps) +
        config.wheels.topic + Format(" (%d)", cut.wheel_gaps));
  }
  report->runs = {SummaryRun(config.robot, cut.motions)};
  Dataset out;
  out.name = config.name;
  out.format = "odocal/1";
  out.robot = config.robot;
  out.robot.counts_per_rev = kRadiansPerRev;
  out.type = ExperimentType::kRelativeMotions;
  out.motions_yaw_only = sensor.gyro;
  // The sensor is on the wheels' clock now; a fixed mount is the config's.
  if (!sensor.gyro) out.ground_truth_sensor = config.truth.sensor;
  out.ground_truth_sensor.clock_offset_fixed = true;
  out.ground_truth_sensor.clock_offset_s = 0.0;
  DatasetRun run;
  run.id = "run-01";
  run.motions = std::move(cut.motions);
  out.runs.push_back(std::move(run));
  *dataset = std::move(out);
  return true;
}

}  // namespace odocal::internal
