// odocal.Robot and odocal.Run (python/src/run_binding.h): runs from numpy
// arrays, checked as the dataset loader checks files (time increasing, whole
// counts, finite poses); errors name the run and the field.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "odocal/files.h"
#include "pybind11/numpy.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"
#include "python/src/run_binding.h"

namespace odocal::python {
namespace {

namespace py = pybind11;

using DoubleArray =
    py::array_t<double, py::array::c_style | py::array::forcecast>;

constexpr double kTwoPi = 6.283185307179586;
// Counts are exact in a double below 2^53.
constexpr double kMaxExactCount = 9007199254740992.0;

// 'value' as an array of doubles, refusing what is not real numbers: a
// complex array would lose its imaginary part, a datetime64 or timedelta64
// array become its raw ticks, a bool array 0/1 and text any number
// forcecast makes of it.
DoubleArray RealArray(const std::string& what, const py::object& value) {
  const py::array any = py::array::ensure(value);
  if (!any) RaiseInput(what + ": expected an array of real numbers");
  const char kind = any.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f') {
    RaiseInput(what + ": expected real numbers, got an array of dtype " +
               py::str(any.dtype()).cast<std::string>());
  }
  return DoubleArray::ensure(any);
}

std::vector<double> ToVector(const std::string& what, const py::object& value) {
  const DoubleArray array = RealArray(what, value);
  if (!array || array.ndim() != 1) RaiseInput(what + ": expected a 1-D array");
  std::vector<double> out(array.data(), array.data() + array.size());
  for (size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(out[i])) {
      RaiseInput(what + "[" + std::to_string(i) + "]: not finite");
    }
  }
  return out;
}

int64_t ToCount(const std::string& what, size_t i, double value) {
  if (value != std::floor(value) || std::fabs(value) > kMaxExactCount) {
    RaiseInput(what + "[" + std::to_string(i) +
               "]: not an integer count below 2^53: " + FormatDouble(value));
  }
  return static_cast<int64_t>(value);
}

void CheckIncreasing(const std::string& id, const std::vector<double>& t_s) {
  for (size_t i = 1; i < t_s.size(); ++i) {
    if (!(t_s[i] > t_s[i - 1])) {
      RaiseInput("run " + id + ": t_s[" + std::to_string(i) +
                 "]: time does not increase");
    }
  }
}

void SetEncoders(const std::string& id,
                 const py::object& t_s_obj,
                 const py::object& left_obj,
                 const py::object& right_obj,
                 DatasetRun* run) {
  const std::string prefix = "run " + id + ": ";
  const std::vector<double> t_s = ToVector(prefix + "t_s", t_s_obj);
  const std::vector<double> left = ToVector(prefix + "left_ticks", left_obj);
  const std::vector<double> right = ToVector(prefix + "right_ticks", right_obj);
  if (left.size() != t_s.size() || right.size() != t_s.size()) {
    RaiseInput(prefix + "t_s, left_ticks and right_ticks differ in length");
  }
  CheckIncreasing(id, t_s);
  for (size_t i = 0; i < t_s.size(); ++i) {
    run->encoders.push_back({t_s[i],
                             ToCount(prefix + "left_ticks", i, left[i]),
                             ToCount(prefix + "right_ticks", i, right[i])});
  }
}

void SetGroundTruth(const std::string& id,
                    const py::object& value,
                    DatasetRun* run) {
  const std::string prefix = "run " + id + ": ground_truth";
  const DoubleArray array = RealArray(prefix, value);
  if (!array || array.ndim() != 2 || array.shape(1) != 4) {
    RaiseInput(prefix + ": expected an (N, 4) array of t_s, x_m, y_m, yaw_rad");
  }
  const auto rows = array.unchecked<2>();
  std::vector<double> t_s;
  for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
    for (int j = 0; j < 4; ++j) {
      if (!std::isfinite(rows(i, j))) {
        RaiseInput(prefix + "[" + std::to_string(i) + "]: not finite");
      }
    }
    run->ground_truth.push_back(
        {rows(i, 0), Pose2{rows(i, 1), rows(i, 2), rows(i, 3)}});
    t_s.push_back(rows(i, 0));
  }
  CheckIncreasing(id, t_s);
}

void SetEnd(const std::string& id, const py::object& value, DatasetRun* run) {
  const std::vector<double> end = ToVector("run " + id + ": end", value);
  if (end.size() != 2 && end.size() != 3) {
    RaiseInput("run " + id +
               ": end: expected (x_m, y_m) or (x_m, y_m, yaw_rad)");
  }
  run->has_end = true;
  run->has_end_yaw = end.size() == 3;
  run->end = Pose2{end[0], end[1], run->has_end_yaw ? end[2] : 0.0};
}

Direction ParseDirection(const std::string& id, const std::string& name) {
  for (Direction d : {Direction::kCw, Direction::kCcw, Direction::kNone}) {
    if (name == DirectionName(d)) return d;
  }
  RaiseInput("run " + id + ": direction: expected cw, ccw or none, got \"" +
             name + "\"");
}

PyRun MakeRun(const std::string& id,
              const std::string& direction,
              const py::object& t_s,
              const py::object& left_ticks,
              const py::object& right_ticks,
              const py::object& left_rad,
              const py::object& right_rad,
              const py::object& end,
              const py::object& ground_truth,
              bool commanded) {
  if (id.empty()) RaiseInput("run: id: empty");
  PyRun out;
  out.run.id = id;
  out.run.direction = ParseDirection(id, direction);
  const bool has_ticks = !left_ticks.is_none() || !right_ticks.is_none();
  const bool has_angles = !left_rad.is_none() || !right_rad.is_none();
  if (has_ticks && has_angles) {
    RaiseInput("run " + id + ": give counts or wheel angles, not both");
  }
  if (has_ticks) SetEncoders(id, t_s, left_ticks, right_ticks, &out.run);
  if (has_angles) {
    out.angle_t_s = ToVector("run " + id + ": t_s", t_s);
    out.left_rad = ToVector("run " + id + ": left_rad", left_rad);
    out.right_rad = ToVector("run " + id + ": right_rad", right_rad);
    if (out.left_rad.size() != out.angle_t_s.size() ||
        out.right_rad.size() != out.angle_t_s.size()) {
      RaiseInput("run " + id +
                 ": t_s, left_rad and right_rad differ in length");
    }
    CheckIncreasing(id, out.angle_t_s);
  }
  if (!end.is_none()) SetEnd(id, end, &out.run);
  if (!ground_truth.is_none()) SetGroundTruth(id, ground_truth, &out.run);
  out.run.encoders_commanded = commanded && !out.run.encoders.empty();
  return out;
}

py::array_t<double> GroundTruthArray(const DatasetRun& run) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(run.ground_truth.size()), py::ssize_t{4}});
  auto rows = out.mutable_unchecked<2>();
  for (size_t i = 0; i < run.ground_truth.size(); ++i) {
    const TrajectorySample& s = run.ground_truth[i];
    rows(i, 0) = s.t_s;
    rows(i, 1) = s.T_w_b.x_m;
    rows(i, 2) = s.T_w_b.y_m;
    rows(i, 3) = s.T_w_b.yaw_rad;
  }
  return out;
}

template <typename T, typename Field>
py::array_t<T> Column(const DatasetRun& run, Field field) {
  py::array_t<T> out(static_cast<py::ssize_t>(run.encoders.size()));
  T* data = out.mutable_data();
  for (size_t i = 0; i < run.encoders.size(); ++i) {
    data[i] = run.encoders[i].*field;
  }
  return out;
}

py::object EndTuple(const DatasetRun& run) {
  if (!run.has_end) return py::none();
  if (run.has_end_yaw) {
    return py::make_tuple(run.end.x_m, run.end.y_m, run.end.yaw_rad);
  }
  return py::make_tuple(run.end.x_m, run.end.y_m);
}

}  // namespace

// Wheel angles (rad) to cumulative counts: round(angle counts_per_rev / 2 pi).
void ConvertAngles(const RobotParams& robot, PyRun* run) {
  const double counts_per_rad = robot.counts_per_rev / kTwoPi;
  for (size_t i = 0; i < run->angle_t_s.size(); ++i) {
    const std::string where = "run " + run->run.id + ": ";
    const double left = std::round(run->left_rad[i] * counts_per_rad);
    const double right = std::round(run->right_rad[i] * counts_per_rad);
    run->run.encoders.push_back({run->angle_t_s[i],
                                 ToCount(where + "left_rad", i, left),
                                 ToCount(where + "right_rad", i, right)});
  }
}

void BindRobot(py::module_& m) {
  py::class_<RobotParams>(
      m, "Robot", R"(The nominal parameters of a differential-drive robot.

Fields: wheel_diameter_left_m, wheel_diameter_right_m, wheelbase_m (metres)
and counts_per_rev (encoder counts per wheel revolution, may be fractional).
``wheel_diameter_m`` sets both diameters.)")
      .def(py::init([](double wheel_diameter_m,
                       double wheelbase_m,
                       double counts_per_rev,
                       std::optional<double> left_m,
                       std::optional<double> right_m) {
             RobotParams robot;
             robot.wheel_diameter_left_m = left_m.value_or(wheel_diameter_m);
             robot.wheel_diameter_right_m = right_m.value_or(wheel_diameter_m);
             robot.wheelbase_m = wheelbase_m;
             robot.counts_per_rev = counts_per_rev;
             return robot;
           }),
           py::arg("wheel_diameter_m"),
           py::arg("wheelbase_m"),
           py::arg("counts_per_rev"),
           py::kw_only(),
           py::arg("wheel_diameter_left_m") = py::none(),
           py::arg("wheel_diameter_right_m") = py::none())
      .def_readwrite("wheel_diameter_left_m",
                     &RobotParams::wheel_diameter_left_m)
      .def_readwrite("wheel_diameter_right_m",
                     &RobotParams::wheel_diameter_right_m)
      .def_readwrite("wheelbase_m", &RobotParams::wheelbase_m)
      .def_readwrite("counts_per_rev", &RobotParams::counts_per_rev)
      .def_property_readonly("mean_diameter_m", &RobotParams::MeanDiameterM)
      .def("__eq__",
           [](const RobotParams& a, const RobotParams& b) {
             return a.wheel_diameter_left_m == b.wheel_diameter_left_m &&
                    a.wheel_diameter_right_m == b.wheel_diameter_right_m &&
                    a.wheelbase_m == b.wheelbase_m &&
                    a.counts_per_rev == b.counts_per_rev;
           })
      .def("__repr__", [](const RobotParams& r) {
        return "Robot(wheel_diameter_left_m=" +
               FormatDouble(r.wheel_diameter_left_m) +
               ", wheel_diameter_right_m=" +
               FormatDouble(r.wheel_diameter_right_m) +
               ", wheelbase_m=" + FormatDouble(r.wheelbase_m) +
               ", counts_per_rev=" + FormatDouble(r.counts_per_rev) + ")";
      });
}

void BindRun(py::module_& m) {
  py::class_<PyRun>(m, "Run", R"(One run of a dataset (read-only once built).

Encoder counts are cumulative and count up when a wheel drives the robot
forward; give them as ``t_s``, ``left_ticks``, ``right_ticks`` (1-D arrays of
equal length, time strictly increasing, integer counts), or give wheel angles
``left_rad``, ``right_rad`` (radians) instead: the Dataset rounds them to
counts with its robot's counts_per_rev. A UMBmark run (direction "cw" or
"ccw") without either drove the commanded square. ``end`` is the measured
final pose (x_m, y_m[, yaw_rad]) in the run frame; ``ground_truth`` an (N, 4)
array of t_s, x_m, y_m, yaw_rad.)")
      .def(py::init(&MakeRun),
           py::arg("id"),
           py::arg("direction") = "none",
           py::kw_only(),
           py::arg("t_s") = py::none(),
           py::arg("left_ticks") = py::none(),
           py::arg("right_ticks") = py::none(),
           py::arg("left_rad") = py::none(),
           py::arg("right_rad") = py::none(),
           py::arg("end") = py::none(),
           py::arg("ground_truth") = py::none(),
           py::arg("commanded") = false)
      .def_property_readonly("id", [](const PyRun& r) { return r.run.id; })
      .def_property_readonly(
          "direction",
          [](const PyRun& r) { return DirectionName(r.run.direction); })
      .def_property_readonly("t_s",
                             [](const PyRun& r) {
                               return Column<double>(r.run,
                                                     &EncoderSample::t_s);
                             })
      .def_property_readonly("left_ticks",
                             [](const PyRun& r) {
                               return Column<int64_t>(
                                   r.run, &EncoderSample::left_ticks);
                             })
      .def_property_readonly("right_ticks",
                             [](const PyRun& r) {
                               return Column<int64_t>(
                                   r.run, &EncoderSample::right_ticks);
                             })
      .def_property_readonly(
          "commanded", [](const PyRun& r) { return r.run.encoders_commanded; })
      .def_property_readonly("end",
                             [](const PyRun& r) { return EndTuple(r.run); })
      .def_property_readonly(
          "ground_truth",
          [](const PyRun& r) { return GroundTruthArray(r.run); })
      .def("__repr__", [](const PyRun& r) {
        return "Run(id='" + r.run.id + "', direction='" +
               DirectionName(r.run.direction) +
               "', samples=" + std::to_string(r.run.encoders.size()) + ")";
      });
}

}  // namespace odocal::python
