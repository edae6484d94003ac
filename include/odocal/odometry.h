// Dead-reckoning odometry from cumulative encoder counts (CONVENTIONS §2),
// and the counts a controller commands for a UMBmark square (§7).
//
// Units & frames: metres, radians. Poses T_o_b are in the run frame, starting
// at (0, 0, 0) at the first sample.
#ifndef ODOCAL_ODOMETRY_H_
#define ODOCAL_ODOMETRY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/types.h"

namespace odocal {

// The final pose of 'log' integrated with 'robot' (exact arcs per sample).
Pose2 IntegrateOdometry(const RobotParams& robot,
                        const std::vector<EncoderSample>& log);

// The pose at every sample of 'log' (same length as 'log'; the first is the
// origin).
std::vector<Pose2> OdometryTrajectory(const RobotParams& robot,
                                      const std::vector<EncoderSample>& log);

// Path length of the odometry, sum of |ds| over the samples, in metres.
double OdometryPathLengthM(const RobotParams& robot,
                           const std::vector<EncoderSample>& log);

// The most samples one commanded square may have (about 1.2 GB of counts):
// a bound checked before anything is allocated.
constexpr int64_t kMaxCommandedSquareSamples = 50'000'000;

// The counts a controller with parameters 'controller' commands for one
// square of side 'side_m' in 'direction' (kCw or kCcw): four straights and
// four 90-degree turns in place, each segment split into samples dt_s apart
// at wheel speed speed_mps (CONVENTIONS §7), into '*counts'. The first
// sample is t = 0 with zero counts. Returns false and fills 'error' (may be
// null) when the controller is invalid, the direction is neither, side_m,
// speed_mps or dt_s is not positive and finite, or the square would need
// more than kMaxCommandedSquareSamples samples.
bool CommandedSquareCounts(const RobotParams& controller,
                           double side_m,
                           Direction direction,
                           double speed_mps,
                           double dt_s,
                           std::vector<EncoderSample>* counts,
                           std::string* error);

}  // namespace odocal

#endif  // ODOCAL_ODOMETRY_H_
