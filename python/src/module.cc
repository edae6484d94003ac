// odocal._odocal: the Python bindings of the odocal library (docs/python.md).
// Errors follow the CLI: what exits 2 raises UsageError, 3 InputError and 4
// EstimationError, with the one-line message the CLI prints after "odocal: ".
// Every call that loads, solves or simulates releases the GIL.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/methods.h"
#include "odocal/refinement.h"
#include "odocal/ros_import.h"
#include "odocal/simulation.h"
#include "odocal/version.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"

namespace odocal::python {

namespace py = pybind11;

namespace {

Exceptions g_exceptions;

// Reads keyword 'name' of 'kwargs' as T, raising UsageError on a bad type.
template <typename T>
void TakeOption(const py::dict& kwargs, const char* name, T* value) {
  if (!kwargs.contains(name)) return;
  try {
    *value = kwargs[name].cast<T>();
  } catch (const py::cast_error&) {
    RaiseUsage(std::string(name) + ": expected " +
               (std::is_same_v<T, std::string> ? "a str"
                : std::is_same_v<T, int>       ? "an int"
                : std::is_same_v<T, bool>      ? "a bool"
                                               : "a number") +
               ", got " + py::repr(kwargs[name]).cast<std::string>());
  }
}

void CheckKeys(const py::dict& kwargs) {
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    const std::vector<std::string>& known = RefinementOptionNames();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string names;
      for (const std::string& name : known) {
        names += (names.empty() ? "" : ", ") + name;
      }
      RaiseUsage("unknown option \"" + key +
                 "\" (refinement options: " + names + ")");
    }
  }
}

std::vector<std::string> ParseMethods(const py::object& methods) {
  std::vector<std::string> out;
  if (methods.is_none()) return out;
  std::string list;
  if (py::isinstance<py::str>(methods)) {
    list = methods.cast<std::string>();
  } else {
    for (const py::handle& name : methods) {
      list += (list.empty() ? "" : ",") + py::str(name).cast<std::string>();
    }
  }
  std::string error;
  if (!ParseMethodList(list, &out, &error)) RaiseUsage("methods: " + error);
  return out;
}

RefinementOptions ParseRefinement(const py::dict& kwargs) {
  CheckKeys(kwargs);
  RefinementOptions r;
  std::string loss = LossTypeName(r.loss);
  std::string start = StartStrategyName(r.start_strategy);
  double segment_turn_rad = 0.0;
  TakeOption(kwargs, "loss", &loss);
  TakeOption(kwargs, "start", &start);
  TakeOption(kwargs, "loss_scale_m", &r.loss_scale_m);
  TakeOption(kwargs, "max_iterations", &r.max_iterations);
  TakeOption(kwargs, "e_b_min", &r.box.e_b_min);
  TakeOption(kwargs, "e_b_max", &r.box.e_b_max);
  TakeOption(kwargs, "e_d_min", &r.box.e_d_min);
  TakeOption(kwargs, "e_d_max", &r.box.e_d_max);
  TakeOption(kwargs, "e_s_min", &r.box.e_s_min);
  TakeOption(kwargs, "e_s_max", &r.box.e_s_max);
  TakeOption(kwargs, "segment_distance_m", &r.segmentation.max_distance_m);
  TakeOption(kwargs, "segment_turn_rad", &segment_turn_rad);
  TakeOption(kwargs, "estimate_sensor_mount", &r.estimate_sensor_mount);
  TakeOption(kwargs, "max_clock_offset_s", &r.max_clock_offset_s);
  if (!ParseLossType(loss, &r.loss)) {
    RaiseUsage("loss: expected none, huber or cauchy, got \"" + loss + "\"");
  }
  if (!ParseStartStrategy(start, &r.start_strategy)) {
    RaiseUsage("start: expected global or given, got \"" + start + "\"");
  }
  if (segment_turn_rad < 0.0) {
    RaiseUsage("segment_turn_rad: must be >= 0 (0: no limit)");
  }
  r.segmentation.max_turn_rad = segment_turn_rad > 0.0
                                    ? segment_turn_rad
                                    : std::numeric_limits<double>::infinity();
  std::string error;
  if (!r.IsValid(&error)) RaiseUsage(error);
  return r;
}

Dataset LoadDatasetOrRaise(const py::object& path) {
  const std::string dir = PathArg(path);
  Dataset dataset;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = LoadDataset(dir, &dataset, &error);
  }
  if (!ok) RaiseInput(error);
  return dataset;
}

// paths: None (the config's bags: [...]), one path, or a list of paths.
Dataset ImportBagOrRaise(const py::object& paths, const py::object& config) {
  const std::string config_path = PathArg(config);
  std::vector<std::string> bags;
  if (!paths.is_none()) {
    if (py::isinstance<py::str>(paths) || py::isinstance<py::bytes>(paths) ||
        py::hasattr(paths, "__fspath__")) {
      bags.push_back(PathArg(paths));
    } else {
      for (const py::handle& path : paths) bags.push_back(PathArg(path));
    }
  }
  ImportConfig import_config;
  Dataset dataset;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = LoadImportConfig(config_path, &import_config, &error);
    if (ok && bags.empty()) bags = import_config.bags;
    if (ok && bags.empty()) {
      error = config_path +
              ": bags: missing: give paths or list the recordings in the "
              "config (bags: [PATH, ...])";
      ok = false;
    }
    ok = ok && ImportBags(bags, import_config, &dataset, nullptr, &error);
  }
  if (!ok) RaiseInput(error);
  return dataset;
}

CalibrationResult CalibrateOrRaise(const Dataset& dataset,
                                   const py::object& methods,
                                   const std::string& ros_method,
                                   const py::kwargs& refinement) {
  CalibrationOptions options = ParseCalibrationOptions(methods, refinement);
  options.ros_method = ros_method;
  std::string error;
  if (!options.IsValid(&error)) RaiseUsage("ros_method: " + error);
  CalibrationResult result;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok =
        Calibrate(dataset, options, &result, &error) && result.IsUsable(&error);
  }
  if (!ok) {
    py::object exception = py::reinterpret_borrow<py::object>(
        g_exceptions.estimation)("estimation failed: " + error);
    exception.attr("result") = result.dataset_format.empty()
                                   ? py::none()
                                   : py::cast(std::move(result));
    PyErr_SetObject(g_exceptions.estimation, exception.ptr());
    throw py::error_already_set();
  }
  return result;
}

Dataset SimulateOrRaise(const RobotParams& robot,
                        double e_b,
                        double e_d,
                        double e_s,
                        const std::string& diameter_model,
                        double side_m,
                        int runs_per_direction,
                        double speed_mps,
                        double dt_s,
                        double slip_std,
                        double endpoint_std_m,
                        const py::object& yaw_std_rad,
                        uint64_t seed,
                        const std::string& name) {
  SimulationOptions options;
  options.nominal = robot;
  options.errors = {e_b, e_d, e_s};
  if (!ParseDiameterModel(diameter_model, &options.diameter_model)) {
    RaiseUsage("diameter_model: expected avg, left or right, got \"" +
               diameter_model + "\"");
  }
  options.side_m = side_m;
  options.runs_per_direction = runs_per_direction;
  options.speed_mps = speed_mps;
  options.dt_s = dt_s;
  options.slip_std = slip_std;
  options.endpoint_std_m = endpoint_std_m;
  options.yaw_std_rad =
      yaw_std_rad.is_none() ? -1.0 : yaw_std_rad.cast<double>();
  options.seed = seed;
  options.name = name;
  Dataset dataset;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = SimulateUmbmark(options, &dataset, &error);
  }
  if (!ok) RaiseUsage(error);
  return dataset;
}

PyObject* NewException(py::module_& m,
                       const char* name,
                       PyObject* base,
                       const char* doc) {
  const std::string qualified = std::string("odocal.") + name;
  PyObject* type =
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::reinterpret_borrow<py::object>(type));
  return type;  // The module keeps a reference for the process lifetime.
}

}  // namespace

const Exceptions& GetExceptions() { return g_exceptions; }

void RegisterExceptions(py::module_& m) {
  g_exceptions.error = NewException(
      m, "Error", PyExc_Exception, "Base class of every odocal error.");
  g_exceptions.usage =
      NewException(m,
                   "UsageError",
                   g_exceptions.error,
                   "An argument out of its range (what the CLI exits 2 on).");
  g_exceptions.input = NewException(
      m,
      "InputError",
      g_exceptions.error,
      "Invalid or unreadable input: a dataset file, a run array (exit 3).");
  g_exceptions.estimation = NewException(
      m,
      "EstimationError",
      g_exceptions.error,
      "A method could not estimate (exit 4); .result holds the partial "
      "Result (None when there is none).");
}

void Raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

std::string PathArg(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

CalibrationOptions ParseCalibrationOptions(const py::object& methods,
                                           const py::dict& refinement) {
  CalibrationOptions options;
  options.methods = ParseMethods(methods);
  // An explicit e_b_max holds for a skid-steer dataset too.
  options.keep_e_b_max = refinement.contains("e_b_max");
  options.refinement = ParseRefinement(refinement);
  return options;
}

PYBIND11_MODULE(_odocal, m) {
  m.doc() = "Bindings of the odocal C++ library; import odocal instead.";
  m.attr("__version__") = kVersion;
  RegisterExceptions(m);
  BindDataset(m);
  BindResult(m);
  BindDesign(m);
  BindBatch(m);
  m.def("paper_robot",
        &PaperRobot,
        "The seed paper's robot: 0.150 m wheels, b = 0.385 m, 10000 "
        "counts/rev. Robot() has no defaults: a robot is always stated.");
  m.def("known_methods",
        &KnownMethodNames,
        "Every method odocal knows, in report order.");
  m.def("load_dataset",
        &LoadDatasetOrRaise,
        py::arg("path"),
        "Loads an odocal dataset directory (dataset.yaml) or an OptiOdom "
        "recording; raises InputError with the CLI's message.");
  m.def("import_bag",
        &ImportBagOrRaise,
        py::arg("paths"),
        py::arg("config"),
        "Reads ROS bags with an import config like `odocal import`; see "
        "odocal.import_bag.");
  m.def("calibrate",
        &CalibrateOrRaise,
        py::arg("dataset"),
        py::arg("methods") = py::none(),
        py::kw_only(),
        py::arg("ros_method") = "",
        "Calibrates 'dataset' like `odocal calibrate`; see odocal.calibrate.");
  m.def("simulate",
        &SimulateOrRaise,
        py::kw_only(),
        py::arg("robot"),
        py::arg("e_b") = 1.0,
        py::arg("e_d") = 1.0,
        py::arg("e_s") = 1.0,
        py::arg("diameter_model") = "avg",
        py::arg("side_m") = 4.0,
        py::arg("runs_per_direction") = 5,
        py::arg("speed_mps") = 0.2,
        py::arg("dt_s") = 0.1,
        py::arg("slip_std") = 0.0,
        py::arg("endpoint_std_m") = 0.0,
        py::arg("yaw_std_rad") = py::none(),
        py::arg("seed") = 1,
        py::arg("name") = "simulated",
        "Simulates UMBmark squares like `odocal simulate`; see "
        "odocal.simulate.");
}

}  // namespace odocal::python
