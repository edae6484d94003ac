// How a dataset's ground truth is aligned with its wheels before the
// refinement compares them (docs/refinement.md, "Sensor mount and clock"):
// the ground truth is the pose T_w_s of a sensor s rigidly mounted at
// S = T_b_s in the base frame b, stamped on a clock that runs
// clock_offset_s ahead of the wheels' clock. A segment's measured base
// motion is then the conjugate S * T_s0_s1 * S^-1 of the sensor's motion,
// and its wheel counts are those between the truth's stamps minus the offset.
//
// This file holds the closed-form starts of both: the mount from short
// windows of motion (linear in cos(yaw), sin(yaw) and the lever arm), and the
// clock offset from the cross-correlation of the two yaw rates.
//
// Units & frames: metres, radians, seconds. S = (x_m, y_m) the lever arm in
// b, yaw_rad the yaw of s relative to b (CCW positive, any value).
#ifndef ODOCAL_REFINE_GROUND_TRUTH_ALIGNMENT_H_
#define ODOCAL_REFINE_GROUND_TRUTH_ALIGNMENT_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal::internal {

struct GroundTruthAlignment {
  Pose2 T_b_s;                  // Identity: the truth is the base itself.
  double clock_offset_s = 0.0;  // Truth stamp minus wheel stamp.
};

// T_a_b * T_b_c and T_a_b^-1 of public poses, the yaw normalised into
// [-pi, pi) (Compose and Inverse of core/pose2.h).
Pose2 ComposePoses(const Pose2& T_a_b, const Pose2& T_b_c);
Pose2 InversePose(const Pose2& T_a_b);
// The base motion T_b0_b1 = T_b_s * T_s0_s1 * T_b_s^-1.
Pose2 BaseMotionFromSensorMotion(const Pose2& T_b_s, const Pose2& T_s0_s1);

// The closed-form mount from windows of about kMountWindow_m of travel or
// kMountWindow_rad of turn of every trajectory run: with the nominal
// odometry O and the sensor motion M of a window,
//   t_O = R(yaw) t_M + (I - R(yaw_M)) l
// is linear in (cos(yaw), sin(yaw), l_x, l_y); solved in least squares,
// then yaw = atan2(sin, cos). The lever arm is solved only when the windows'
// rotations determine it (else *lever_arm_observed = false and l = 0). False
// and 'reason' when the windows do not move enough to see the yaw.
struct MountStart {
  Pose2 T_b_s;
  bool lever_arm_observed = false;
  int num_windows = 0;
};
bool ClosedFormMount(const Dataset& dataset,
                     double clock_offset_s,
                     MountStart* start,
                     std::string* reason);

// The clock offset in [-max_abs_s, max_abs_s] that maximises the normalised
// cross-correlation of the truth's yaw rate with the nominal odometry's (a
// yaw rate is the same for the base and any rigidly mounted sensor), on a
// grid of kClockGrid_s, refined by a parabola through the peak. False and
// 'reason' when the yaw rates do not vary enough to show it (a drive without
// turns, or a peak below kMinClockCorrelation). The lagged sums are shared
// with ros's EstimateClockOffset (util/lagged_sums.h); the normalisation and
// the peak rules are not, for the reasons docs/architecture.md gives.
struct ClockStart {
  double clock_offset_s = 0.0;
  double peak_correlation = 0.0;
};
bool CoarseClockOffset(const Dataset& dataset,
                       double max_abs_s,
                       ClockStart* start,
                       std::string* reason);

// The fraction of the ground truth's travel that is sideways in the robot
// frame, over windows as ClosedFormMount's: per window the base motion
// S * M * S^-1, its component perpendicular to the chord direction
// yaw_M / 2 (a constant-curvature arc moves along it, whatever E), summed
// and divided by the summed translation. ~0 for a differential drive up to
// slip and noise; an omnidirectional or mecanum base driving sideways is
// not. 0 when nothing moves.
double SidewaysFraction(const Dataset& dataset,
                        const GroundTruthAlignment& alignment);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_GROUND_TRUTH_ALIGNMENT_H_
