// The clock offset between a motion sensor (a drifting odometry, a gyro)
// and the wheels, from their yaw rates (docs/ros.md, "Relative motions"):
// the yaw rate is the same for the base and any rigidly mounted sensor, so
// the offset is where the two rates correlate best. Found before the
// recording is cut into intervals, which need the sensor on the wheels'
// clock. The lagged sums are shared with refine's CoarseClockOffset
// (util/lagged_sums.h); the normalisation and the peak rules are not, for
// the reasons docs/architecture.md gives.
//
// Units & frames: times in seconds (each series on its own clock, both
// counted from the same origin), headings in radians (unwrapped, CCW
// positive), offsets = the sensor's time minus the wheels' time of the same
// instant.
#ifndef ODOCAL_ROS_CLOCK_OFFSET_H_
#define ODOCAL_ROS_CLOCK_OFFSET_H_

#include <string>
#include <vector>

namespace odocal::internal {

// A heading over time: t_s increasing, yaw_rad unwrapped.
struct YawSeries {
  std::vector<double> t_s;
  std::vector<double> yaw_rad;
};

// The wheels over time: each wheel's cumulative angle (rad, forward
// positive) and the nominal robot's heading, at the same increasing times.
struct WheelSeries {
  std::vector<double> t_s;
  std::vector<double> left_rad;
  std::vector<double> right_rad;
  std::vector<double> nominal_yaw_rad;
};

// How far the estimate searches either way: as the refinement's default
// max_clock_offset_s (refinement.h), beyond which a clock is set by hand.
constexpr double kMaxEstimatedClockOffset_s = 5.0;

struct ClockOffsetEstimate {
  double clock_offset_s = 0.0;
  // The coarse peak's correlation of the sensor's yaw rate with the nominal
  // robot's, and the fine fit's R^2 at the offset (see below).
  double correlation = 0.0;
  double fit = 0.0;
};

// The offset in [-max_abs_s, max_abs_s] at which the sensor's yaw rate
// matches the wheels' best: first the peak of the Pearson correlation with
// the nominal robot's yaw rate on a 20 ms grid (both headings interpolated
// there, rates by central differences over +-0.1 s); then, within one grid
// step of it, the offset that maximises the R^2 of the sensor's mean yaw
// rate over windows between its own readings (from each reading to the
// first one 0.2 s later) regressed on the two wheels' mean angular rates
// over the same windows less the offset, with an intercept: the sensor's
// headings are used as read, and the regression holds exactly for any
// wheel radii, wheelbase and rate bias. In 1 ms steps, then a
// golden-section search to 10 us within the best step. False and 'reason' when
// the rates cannot show it: the wheels' yaw rate hardly varies, the coarse
// peak's correlation is below 0.8 (named with the most negative one when that
// reaches -0.8: a sensor upside down), the sensor turns against the wheels more
// than with them, another peak at least 0.5 s away nearly as high (a periodic
// drive), or the peak at the end of the search window.
bool EstimateClockOffset(const WheelSeries& wheels,
                         const YawSeries& sensor,
                         double max_abs_s,
                         ClockOffsetEstimate* estimate,
                         std::string* reason);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_CLOCK_OFFSET_H_
