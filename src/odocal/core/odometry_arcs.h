// A log's odometry arcs stored once, for a log integrated with several
// robots (the return errors before and after each method's correction, the
// refinement's end terms).
//
// Units & frames: encoder counts; poses as IntegrateOdometry (odometry.h).
#ifndef ODOCAL_CORE_ODOMETRY_ARCS_H_
#define ODOCAL_CORE_ODOMETRY_ARCS_H_

#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// The arcs IntegrateOdometry steps: the log's increments with every maximal
// run of same-curvature increments summed (ForEachMergedIncrement).
std::vector<CountIncrement> OdometryArcs(const std::vector<EncoderSample>& log);

// IntegrateOdometry(robot, log) from OdometryArcs(log): the same steps,
// equal to the bit.
Pose2 IntegrateOdometryArcs(const RobotParams& robot,
                            const std::vector<CountIncrement>& arcs);

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_ODOMETRY_ARCS_H_
