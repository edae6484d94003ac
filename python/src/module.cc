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
#include "odocal/input.h"
#include "odocal/methods.h"
#include "odocal/refinement.h"
#include "odocal/refinement_options.h"
#include "odocal/ros_import.h"
#include "odocal/simulation.h"
#include "odocal/version.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"

namespace odocal::python {

namespace py = pybind11;

namespace {

Exceptions g_exceptions;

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

// A keyword's value as the text SetRefinementOption reads, checked for
// the option's kind (a str, a number but not a bool, an int, a bool).
std::string OptionText(const RefinementOptionInfo& info,
                       const py::handle& value) {
  const std::string name = info.name;
  const auto refuse = [&](const char* expected) {
    RaiseUsage(name + ": expected " + expected + ", got " +
               py::repr(value).cast<std::string>());
  };
  const bool is_bool = py::isinstance<py::bool_>(value);
  switch (info.kind) {
    case RefinementOptionKind::kText:
      if (!py::isinstance<py::str>(value)) refuse("a str");
      return value.cast<std::string>();
    case RefinementOptionKind::kBool:
      if (!is_bool) refuse("a bool");
      return value.cast<bool>() ? "true" : "false";
    case RefinementOptionKind::kInteger:
      if (is_bool || !py::isinstance<py::int_>(value)) refuse("an int");
      return py::str(value).cast<std::string>();
    case RefinementOptionKind::kNumber:
      break;
  }
  if (is_bool ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))) {
    refuse("a number");
  }
  // repr of a float reads back exactly (the shortest round-trip digits).
  return py::repr(py::float_(py::reinterpret_borrow<py::object>(value)))
      .cast<std::string>();
}

// The keywords through the library's one setter, from the library's
// defaults (refinement_options.h): they mean what the CLI flags mean.
RefinementOptions ParseRefinement(const py::dict& kwargs) {
  CheckKeys(kwargs);
  RefinementOptions r;
  std::string error;
  for (const RefinementOptionInfo& info : RefinementOptionTable()) {
    if (!kwargs.contains(info.name)) continue;
    if (!SetRefinementOption(
            info.name, OptionText(info, kwargs[info.name]), &r, &error)) {
      RaiseUsage(error);
    }
  }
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
    // The library's detector: a bag gets the reason, not "no dataset".
    InputOptions options;
    options.config_hint = "read it with odocal.import_bag(path, config)";
    ok = LoadInput(dir, options, &dataset, nullptr, &error);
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
    if (ok && bags.empty()) {
      // The config's own bags (bags: [...]), as the library's loader reads
      // a config's file (odocal/input.h).
      InputOptions options;
      options.config = &import_config;
      options.bags_hint = "give paths";
      ok = LoadInput(import_config.path, options, &dataset, nullptr, &error);
    } else if (ok) {
      ok = ImportBags(bags, import_config, &dataset, nullptr, &error);
    }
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
  std::string field;
  if (!options.IsValid(&error, &field)) {
    // The refinement's errors start with their keyword already.
    RaiseUsage(field == "ros_method" || field == "methods"
                   ? field + ": " + error
                   : error);
  }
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
  m.def(
      "refinement_defaults",
      []() {
        // The library's defaults, as the keywords take them (0 = unlimited).
        const RefinementOptions defaults;
        py::dict out;
        for (const RefinementOptionInfo& info : RefinementOptionTable()) {
          const std::string text = RefinementOptionValue(defaults, info.name);
          switch (info.kind) {
            case RefinementOptionKind::kText:
              out[info.name] = text;
              break;
            case RefinementOptionKind::kBool:
              out[info.name] = text == "true";
              break;
            case RefinementOptionKind::kInteger:
              out[info.name] = std::stoi(text);
              break;
            case RefinementOptionKind::kNumber:
              out[info.name] = std::stod(text);
              break;
          }
        }
        return out;
      },
      "The refinement keywords of calibrate() and their defaults, from the "
      "library (segment_distance_m and segment_turn_rad: 0 = unlimited).");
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
