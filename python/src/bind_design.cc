// odocal.design_track and odocal.DesignResult: the Monte Carlo track study
// of track_design.h, its JSON as a dict, its table and its SVG.
#include <string>
#include <utility>
#include <vector>

#include "odocal/methods.h"
#include "odocal/track_design.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"

namespace odocal::python {
namespace {

namespace py = pybind11;

// The result with the options it was run with (its JSON echoes them).
struct PyDesign {
  DesignResult result;
  DesignOptions options;
};

// The options of design_track() (usage errors raised as the CLI exits 2),
// then the study.
PyDesign DesignOrRaise(const RobotParams& robot,
                       double speed_mps,
                       double dt_s,
                       std::vector<double> sides_m,
                       int runs_per_direction,
                       double e_b,
                       double e_d,
                       const std::string& diameter_model,
                       const std::string& noise,
                       double slip_std,
                       int trials,
                       uint64_t seed,
                       const py::object& methods,
                       double validation_side_m,
                       int jobs) {
  PyDesign design;
  DesignOptions& o = design.options;
  o.robot = robot;
  o.speed_mps = speed_mps;
  o.dt_s = dt_s;
  o.sides_m = std::move(sides_m);
  o.runs_per_direction = runs_per_direction;
  o.errors = {e_b, e_d, 1.0};
  if (!ParseDiameterModel(diameter_model, &o.diameter_model)) {
    RaiseUsage("diameter_model: expected avg, left or right, got \"" +
               diameter_model + "\"");
  }
  std::string error;
  if (!ParseNoiseModel(noise, &o.noise, &error)) {
    // As the CLI: an unreadable or malformed table file is bad input.
    if (noise.rfind("table:", 0) == 0) RaiseInput(error);
    RaiseUsage(error);
  }
  o.slip_std = slip_std;
  o.trials = trials;
  o.seed = seed;
  o.methods = ParseCalibrationOptions(methods, py::dict()).methods;
  o.validation_side_m = validation_side_m;
  o.jobs = jobs;
  if (!o.IsValid(&error)) RaiseUsage(error);
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = DesignTrack(design.options, &design.result, &error);
  }
  if (!ok) Raise(GetExceptions().estimation, "design-track: " + error);
  return design;
}

}  // namespace

void BindDesign(py::module_& m) {
  py::class_<PyDesign>(m, "DesignResult", R"(The result of design_track().

``to_dict()`` is the JSON of `odocal design-track --json` (odocal-design/1);
``recommended`` maps each method to the square side (m) that calibrates the
validation square best.)")
      .def_property_readonly(
          "recommended",
          [](const PyDesign& d) {
            py::dict out;
            for (const auto& [method, side_m] : d.result.recommended) {
              out[py::str(method)] = side_m;
            }
            return out;
          })
      .def_property_readonly(
          "warnings",
          [](const PyDesign& d) { return DesignFailureWarnings(d.result); })
      .def("to_dict",
           [](const PyDesign& d) {
             return py::module_::import("json").attr("loads")(
                 DesignResultToJson(d.result, d.options));
           })
      .def("table",
           [](const PyDesign& d) { return FormatDesignTable(d.result); })
      .def("svg", [](const PyDesign& d) { return DesignReportSvg(d.result); });
  const DesignOptions defaults;
  m.def("design_track",
        &DesignOrRaise,
        py::kw_only(),
        py::arg("robot"),
        py::arg("speed_mps") = defaults.speed_mps,
        py::arg("dt_s") = defaults.dt_s,
        py::arg("sides_m") = defaults.sides_m,
        py::arg("runs_per_direction") = defaults.runs_per_direction,
        py::arg("e_b") = defaults.errors.e_b,
        py::arg("e_d") = defaults.errors.e_d,
        py::arg("diameter_model") = "avg",
        py::arg("noise") = "paper",
        py::arg("slip_std") = defaults.slip_std,
        py::arg("trials") = defaults.trials,
        py::arg("seed") = defaults.seed,
        py::arg("methods") = py::none(),
        py::arg("validation_side_m") = defaults.validation_side_m,
        py::arg("jobs") = defaults.jobs,
        "Runs the track study like `odocal design-track`; see "
        "odocal.design_track.");
}

}  // namespace odocal::python
