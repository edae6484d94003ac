// Dead-reckoning odometry from cumulative encoder counts (CONVENTIONS §2).
//
// Units & frames: metres, radians. Poses T_o_b are in the run frame, starting
// at (0, 0, 0) at the first sample.
#ifndef ODOCAL_ODOMETRY_H_
#define ODOCAL_ODOMETRY_H_

#include <vector>

#include "odocal/dataset.h"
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

}  // namespace odocal

#endif  // ODOCAL_ODOMETRY_H_
