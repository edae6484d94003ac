// Each run's odometry arcs made once per dataset, so that the return errors
// before and after every method's correction read each run's samples once
// (issue 18 item 4).
//
// Units & frames: as ComputeReturnErrors (closed_form.h).
#ifndef ODOCAL_CLOSED_RUN_ARCS_H_
#define ODOCAL_CLOSED_RUN_ARCS_H_

#include <optional>
#include <string>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/dataset.h"

namespace odocal::internal {

struct RunArcs {
  // Indexed like Dataset::runs: OdometryArcs of the run's counts (RunCounts)
  // for the square runs with a measured end whose counts are available;
  // nullopt otherwise (ComputeReturnErrors then reads the run as before and
  // reports why it cannot).
  std::vector<std::optional<std::vector<CountIncrement>>> of_run;
};

RunArcs MakeRunArcs(const Dataset& dataset);

// ComputeReturnErrors(dataset, odometry_robot, errors, error) with the runs'
// arcs from 'arcs' (made by MakeRunArcs(dataset); may be null): the same
// results to the bit and the same errors.
bool ComputeReturnErrors(const Dataset& dataset,
                         const RunArcs* arcs,
                         const RobotParams& odometry_robot,
                         ReturnErrors* errors,
                         std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_CLOSED_RUN_ARCS_H_
