// Checks of a recording's ground truth against its wheels before any run
// end is taken from it (docs/ros.md, "Ground truth checks"): a stream that
// cannot be the robot's pose during the runs (lost track, jumps, frozen,
// the wrong up axis, wheels that turn or drive against it) is refused with
// the config key that is likely wrong, never calibrated.
//
// Units & frames: metres, radians, seconds on the wheel log's clock; truth
// poses T_w_b in the truth's parent frame w on the ground plane of the
// configured up axis, 'truth_up_m' the coordinate along that axis.
#ifndef ODOCAL_ROS_TRUTH_CHECKS_H_
#define ODOCAL_ROS_TRUTH_CHECKS_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/ros_import.h"
#include "odocal/types.h"

namespace odocal::internal {

// No robot calibrated on a floor moves faster than this (the plausibility
// checks' wheel speed bound, kMaxWheelSpeed_mps); a truth step beyond it
// plus kTruthJumpSlack_m (marker noise, stamp jitter) is a jump.
constexpr double kMaxTruthSpeed_mps = 5.0;
constexpr double kTruthJumpSlack_m = 0.1;
// A robot on a floor keeps its height: the up coordinate may span at most
// this fraction of the ground-plane extent (and at least kMinUpSpan_m, for
// ramps and thresholds) over the runs.
constexpr double kMaxUpSpanFraction = 0.25;
constexpr double kMinUpSpan_m = 0.1;
// The truth's largest distance from a run's start over the wheels' (nominal
// odometry) largest distance, compared when the wheels' is at least
// kMinExcursion_m: outside [kMinExcursionRatio, kMaxExcursionRatio] the
// truth is frozen or in other units (E_s and skid steer's E_b up to 2.5 keep
// a real ratio within about [0.35, 2]).
constexpr double kMinExcursion_m = 0.1;
constexpr double kMinExcursionRatio = 0.25;
constexpr double kMaxExcursionRatio = 4.0;
// Net heading changes of truth and wheels over a run are compared when
// either reaches kMinTurnToCompare_rad: opposite signs, or a magnitude ratio
// outside [1 / kMaxTurnRatio, kMaxTurnRatio] (E_b of a skid-steer robot
// reaches 2.5), are refused.
constexpr double kMinTurnToCompare_rad = 1.5707963267948966;  // pi/2.
constexpr double kMaxTurnRatio = 3.0;
// The truth's forward motion (along its heading) and the wheels' signed
// distance are compared on kForwardWindows equal windows of each run that
// drives at least kMinExcursion_m; a cosine below kMinForwardCosine means
// the two drive opposite ways (-1) or the body's x axis is turned more
// than 60 degrees from the robot's forward axis (the cosine of the turn).
constexpr int kForwardWindows = 16;
constexpr double kMinForwardCosine = 0.5;

// Refuses (false, 'error' naming the key) a ground truth that cannot be the
// robot's pose during the runs of 'dataset' (rows: their time spans), from
// 'truth_w' (sorted by time) and the up coordinates 'truth_up_m' (same
// length).
bool CheckTruthAgainstWheels(const ImportConfig& config,
                             const std::vector<TrajectorySample>& truth_w,
                             const std::vector<double>& truth_up_m,
                             const Dataset& dataset,
                             const std::vector<ImportedRun>& rows,
                             std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_TRUTH_CHECKS_H_
