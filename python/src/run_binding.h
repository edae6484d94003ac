// odocal.Robot and odocal.Run: the robot and a run of a dataset built from
// numpy arrays (dataset.h, types.h). Shared with the Dataset binding.
//
// Units & frames: metres, radians, seconds; counts cumulative, counting up
// when a wheel drives the robot forward; poses in the run frame.
#ifndef ODOCAL_PYTHON_SRC_RUN_BINDING_H_
#define ODOCAL_PYTHON_SRC_RUN_BINDING_H_

#include <vector>

#include "odocal/dataset.h"
#include "odocal/types.h"
#include "pybind11/pybind11.h"

namespace odocal::python {

// A run as Python builds it: the dataset run, plus wheel angles (rad) that
// the Dataset turns into counts with its robot's counts_per_rev.
struct PyRun {
  DatasetRun run;
  std::vector<double> angle_t_s, left_rad, right_rad;
};

// Appends the wheel angles of 'run' to its counts: round(angle
// counts_per_rev / 2 pi). Raises InputError beyond 2^53 counts.
void ConvertAngles(const RobotParams& robot, PyRun* run);

void BindRobot(pybind11::module_& module);
void BindRun(pybind11::module_& module);

}  // namespace odocal::python

#endif  // ODOCAL_PYTHON_SRC_RUN_BINDING_H_
