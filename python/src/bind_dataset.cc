// odocal.Dataset: the dataset model of odocal/dataset.h, built from Run
// objects (run_binding.h) or loaded from a directory.
//
// A Dataset is immutable once built (every property is read-only and returns
// a copy), so that calibrate() can release the GIL and read it from C++
// while other Python threads hold the same object.
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/methods.h"
#include "odocal/types.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"
#include "python/src/run_binding.h"

namespace odocal::python {
namespace {

namespace py = pybind11;

ExperimentType ParseType(const std::string& name,
                         const std::vector<PyRun>& runs) {
  if (name.empty()) {
    for (const PyRun& run : runs) {
      if (run.run.direction != Direction::kNone)
        return ExperimentType::kUmbmark;
    }
    return ExperimentType::kTrajectories;
  }
  for (ExperimentType t :
       {ExperimentType::kUmbmark, ExperimentType::kTrajectories}) {
    if (name == ExperimentTypeName(t)) return t;
  }
  RaiseInput("type: expected umbmark or trajectories, got \"" + name + "\"");
}

// A truth ratio: a real Python or numpy number (not a bool), finite and
// positive; InputError naming the key otherwise.
double TruthRatio(const std::string& name, const py::handle& value) {
  const bool number =
      (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) ||
       py::hasattr(value, "__float__")) &&
      !py::isinstance<py::bool_>(value) && !py::isinstance<py::str>(value) &&
      !PyComplex_Check(value.ptr());
  const std::string type =
      py::str(value.get_type().attr("__name__")).cast<std::string>();
  if (!number) {
    RaiseInput("truth: " + name + ": expected a number, got " + type);
  }
  double ratio = 0.0;
  try {
    ratio = py::float_(py::reinterpret_borrow<py::object>(value));
  } catch (const py::error_already_set&) {
    RaiseInput("truth: " + name + ": expected a number, got " + type);
  }
  if (!(ratio > 0.0) || !std::isfinite(ratio)) {
    RaiseInput("truth: " + name + ": expected a positive finite number, got " +
               FormatDouble(ratio));
  }
  return ratio;
}

void SetTruth(const py::object& truth, Dataset* dataset) {
  if (truth.is_none()) return;
  if (!py::isinstance<py::dict>(truth)) {
    RaiseInput(
        "truth: expected a dict {\"E_b\", \"E_d\", \"E_s\", "
        "\"diameter_model\"}, got " +
        py::str(truth.get_type().attr("__name__")).cast<std::string>());
  }
  const py::dict dict = truth.cast<py::dict>();
  dataset->has_truth = true;
  for (const auto& [key, value] : dict) {
    if (!py::isinstance<py::str>(key)) {
      RaiseInput("truth: keys must be str (E_b, E_d, E_s, diameter_model)");
    }
    const std::string name = key.cast<std::string>();
    if (name == "E_b") {
      dataset->truth.e_b = TruthRatio(name, value);
    } else if (name == "E_d") {
      dataset->truth.e_d = TruthRatio(name, value);
    } else if (name == "E_s") {
      dataset->truth.e_s = TruthRatio(name, value);
    } else if (name == "diameter_model") {
      if (!py::isinstance<py::str>(value)) {
        RaiseInput("truth: diameter_model: expected avg, left or right");
      }
      if (!ParseDiameterModel(value.cast<std::string>(),
                              &dataset->truth_model)) {
        RaiseInput("truth: diameter_model: expected avg, left or right");
      }
    } else {
      RaiseInput("truth: unknown key \"" + name +
                 "\" (E_b, E_d, E_s, "
                 "diameter_model)");
    }
  }
}

Dataset MakeDataset(const RobotParams& robot,
                    std::vector<PyRun> runs,
                    const std::string& name,
                    const std::string& type,
                    double side_m,
                    double speed_mps,
                    double dt_s,
                    double position_std_m,
                    double yaw_std_rad,
                    int counter_bits,
                    const py::object& truth) {
  std::string error;
  if (!robot.IsValid(&error)) RaiseInput("robot: " + error);
  Dataset dataset;
  dataset.name = name;
  dataset.format = "in-memory";
  dataset.robot = robot;
  dataset.type = ParseType(type, runs);
  if (dataset.type == ExperimentType::kUmbmark && !(side_m > 0.0)) {
    RaiseInput("side_m: a UMBmark dataset needs a positive square side");
  }
  if (!(speed_mps > 0.0) || !(dt_s > 0.0)) {
    RaiseInput("speed_mps, dt_s: must be positive");
  }
  if (counter_bits < 0 || counter_bits > 64) {
    RaiseInput("counter_bits: expected 0 (no wrap) to 64");
  }
  dataset.side_m = side_m;
  dataset.speed_mps = speed_mps;
  dataset.dt_s = dt_s;
  dataset.counter_bits = counter_bits;
  dataset.has_measurement = position_std_m > 0.0 || yaw_std_rad > 0.0;
  dataset.measurement = {position_std_m, yaw_std_rad};
  SetTruth(truth, &dataset);
  if (runs.empty()) RaiseInput("runs: empty");
  std::set<std::string> ids;
  for (PyRun& run : runs) {
    if (!ids.insert(run.run.id).second) {
      RaiseInput("run " + run.run.id + ": duplicate id");
    }
    ConvertAngles(robot, &run);
    if (run.run.encoders.empty()) {
      std::vector<EncoderSample> storage;
      if (RunCounts(dataset, run.run, &storage, &error) == nullptr) {
        RaiseInput(error);
      }
      run.run.encoders = std::move(storage);
      run.run.encoders_commanded = true;
    }
    dataset.runs.push_back(std::move(run.run));
  }
  return dataset;
}

py::object TruthDict(const Dataset& d) {
  if (!d.has_truth) return py::none();
  py::dict truth;
  truth["E_b"] = d.truth.e_b;
  truth["E_d"] = d.truth.e_d;
  truth["E_s"] = d.truth.e_s;
  truth["diameter_model"] = DiameterModelName(d.truth_model);
  py::object out = truth;
  return out;
}

// {"mount": None | {x_m, y_m, yaw_rad}, "clock_offset_s": None | float}:
// None where the refinement estimates it.
py::dict GroundTruthSensorDict(const Dataset& d) {
  const GroundTruthSensor& sensor = d.ground_truth_sensor;
  py::dict out;
  out["mount"] = py::none();
  if (sensor.mount_fixed) {
    py::dict mount;
    mount["x_m"] = sensor.mount.x_m;
    mount["y_m"] = sensor.mount.y_m;
    mount["yaw_rad"] = sensor.mount.yaw_rad;
    out["mount"] = mount;
  }
  out["clock_offset_s"] = sensor.clock_offset_fixed
                              ? py::object(py::float_(sensor.clock_offset_s))
                              : py::object(py::none());
  return out;
}

}  // namespace

void BindDataset(py::module_& m) {
  BindRobot(m);
  BindRun(m);
  py::class_<Dataset>(
      m, "Dataset", R"(A calibration dataset (read-only once built).

Build one from Run objects, or load one with odocal.load_dataset(path).
``type`` is "umbmark" or "trajectories" (default: umbmark when a run has a
direction). ``side_m`` is the UMBmark square side; ``speed_mps`` and
``dt_s`` generate the commanded counts of runs without a log;
``position_std_m`` and ``yaw_std_rad`` are the end-pose measurement noise
(<= 0: unknown); ``truth`` a dict {"E_b", "E_d", "E_s", "diameter_model"}
of known errors (reported, never used).)")
      .def(py::init(&MakeDataset),
           py::arg("robot"),
           py::arg("runs"),
           py::kw_only(),
           py::arg("name") = "in-memory",
           py::arg("type") = "",
           py::arg("side_m") = 0.0,
           py::arg("speed_mps") = 0.2,
           py::arg("dt_s") = 0.1,
           py::arg("position_std_m") = 0.0,
           py::arg("yaw_std_rad") = 0.0,
           py::arg("counter_bits") = 0,
           py::arg("truth") = py::none())
      .def_property_readonly("name", [](const Dataset& d) { return d.name; })
      .def_property_readonly("source_path",
                             [](const Dataset& d) { return d.source_path; })
      .def_property_readonly("format",
                             [](const Dataset& d) { return d.format; })
      .def_property_readonly("robot", [](const Dataset& d) { return d.robot; })
      .def_property_readonly(
          "type", [](const Dataset& d) { return ExperimentTypeName(d.type); })
      .def_property_readonly("side_m",
                             [](const Dataset& d) { return d.side_m; })
      .def_property_readonly("speed_mps",
                             [](const Dataset& d) { return d.speed_mps; })
      .def_property_readonly("dt_s", [](const Dataset& d) { return d.dt_s; })
      .def_property_readonly("counter_bits",
                             [](const Dataset& d) { return d.counter_bits; })
      .def_property_readonly(
          "position_std_m",
          [](const Dataset& d) {
            return d.has_measurement ? d.measurement.position_std_m : 0.0;
          })
      .def_property_readonly(
          "yaw_std_rad",
          [](const Dataset& d) {
            return d.has_measurement ? d.measurement.yaw_std_rad : 0.0;
          })
      .def_property_readonly("truth", &TruthDict)
      .def_property_readonly("skid_steer",
                             [](const Dataset& d) { return d.skid_steer; })
      .def_property_readonly("ground_truth_sensor", &GroundTruthSensorDict)
      .def_property_readonly("warnings",
                             [](const Dataset& d) { return d.warnings; })
      .def_property_readonly("runs",
                             [](const Dataset& d) {
                               std::vector<PyRun> runs;
                               for (const DatasetRun& run : d.runs) {
                                 runs.push_back(PyRun{run, {}, {}, {}});
                               }
                               return runs;
                             })
      .def("supported_methods",
           &SupportedMethods,
           "The methods this dataset can be calibrated with, in report order.")
      .def(
          "write",
          [](const Dataset& d, const std::string& dir) {
            std::string error;
            bool ok = false;
            {
              py::gil_scoped_release release;
              ok = WriteDataset(d, dir, &error);
            }
            if (!ok) RaiseInput(error);
          },
          py::arg("dir"),
          "Writes the dataset as an odocal dataset directory (dataset.yaml "
          "and one CSV per logged run), all files or none. Raises InputError.")
      .def("__len__", [](const Dataset& d) { return d.runs.size(); })
      .def("__repr__", [](const Dataset& d) {
        return "Dataset(name='" + d.name + "', type='" +
               ExperimentTypeName(d.type) +
               "', runs=" + std::to_string(d.runs.size()) + ")";
      });
}

}  // namespace odocal::python
