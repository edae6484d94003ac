// What the parts of the odocal Python module (odocal._odocal) share: the
// exception classes, the helpers that raise them, and the functions that
// register each group of classes on the module.
//
// Units & frames: as the library (odocal/odocal.h): SI units, poses in each
// run's frame (x forward, y left, yaw CCW positive).
#ifndef ODOCAL_PYTHON_SRC_BINDING_H_
#define ODOCAL_PYTHON_SRC_BINDING_H_

#include <string>

#include "odocal/calibration.h"
#include "pybind11/pybind11.h"

namespace odocal::python {

// odocal.Error and its subclasses, one per failure class of the CLI
// (exit 2 usage, 3 input, 4 estimation). Set by RegisterExceptions.
struct Exceptions {
  PyObject* error = nullptr;
  PyObject* usage = nullptr;
  PyObject* input = nullptr;
  PyObject* estimation = nullptr;
};
const Exceptions& GetExceptions();
void RegisterExceptions(pybind11::module_& module);

// Sets the Python exception 'type' with 'message' and throws
// pybind11::error_already_set (which pybind11 hands to Python as is).
[[noreturn]] void Raise(PyObject* type, const std::string& message);
[[noreturn]] inline void RaiseUsage(const std::string& message) {
  Raise(GetExceptions().usage, message);
}
[[noreturn]] inline void RaiseInput(const std::string& message) {
  Raise(GetExceptions().input, message);
}

// A path argument: a str or an os.PathLike (os.fspath), as UTF-8.
std::string PathArg(const pybind11::handle& path);

// Builds CalibrationOptions from the Python arguments of calibrate() and
// calibrate_many(): 'methods' (None, a comma-separated str or a sequence of
// names) and the refinement keywords (loss, loss_scale_m, max_iterations,
// start, e_b_min, ..., e_s_max, segment_distance_m, segment_turn_rad). Raises
// UsageError naming the keyword, like the CLI names the flag.
CalibrationOptions ParseCalibrationOptions(const pybind11::object& methods,
                                           const pybind11::dict& refinement);

// Class registration, one group per file.
void BindDataset(pybind11::module_& module);  // Robot, Run, Dataset.
void BindResult(pybind11::module_& module);   // Estimate, Result, BatchItem.
void BindDesign(pybind11::module_& module);   // DesignResult, design_track.
void BindBatch(pybind11::module_& module);    // BatchIterator, calibrate_many.

}  // namespace odocal::python

#endif  // ODOCAL_PYTHON_SRC_BINDING_H_
