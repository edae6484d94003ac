// odocal.Estimate, odocal.Result and odocal.BatchItem: read-only views of
// CalibrationResult (calibration.h) and BatchItem (batch.h). to_dict() parses
// the JSON the library writes (ResultToJson), so it is the CLI's result JSON
// key for key, whatever fields the result gains.
#include <optional>
#include <string>
#include <vector>

#include "odocal/batch.h"
#include "odocal/calibration.h"
#include "odocal/files.h"
#include "pybind11/eigen.h"
#include "pybind11/stl.h"
#include "python/src/binding.h"

namespace odocal::python {
namespace {

namespace py = pybind11;

py::object JsonLoads(const std::string& json) {
  return py::module_::import("json").attr("loads")(json);
}

// The refinement's result, when the estimate has one.
const RefinementResult* Refinement(const MethodEstimate& e) {
  return e.refinement ? &e.refinement->result : nullptr;
}

std::optional<double> RefinedStd(const MethodEstimate& e,
                                 double RefinementResult::*field) {
  const RefinementResult* r = Refinement(e);
  if (r == nullptr || !r->usable) return std::nullopt;
  if (field == &RefinementResult::e_s_std && !r->estimated_scale) {
    return std::nullopt;
  }
  return r->*field;
}

void BindEstimate(py::module_& m) {
  py::class_<MethodEstimate>(m, "Estimate", R"(One method's estimate.

e_b = b_actual / b_n, e_d = D_R / D_L, e_s = D_a,actual / D_a,n (None when
the method does not estimate it); corrected is the nominal robot with them
applied. The refinement adds standard deviations and ``covariance``, a numpy
array over (E_b, E_d[, E_s]); closed forms have None there.)")
      .def_readonly("method", &MethodEstimate::method)
      .def_readonly("usable", &MethodEstimate::usable)
      .def_readonly("reason", &MethodEstimate::reason)
      .def_readonly("e_b", &MethodEstimate::e_b)
      .def_readonly("e_d", &MethodEstimate::e_d)
      .def_property_readonly("e_s", &MethodEstimate::EstimatedScale)
      .def_property_readonly(
          "corrected", [](const MethodEstimate& e) { return e.corrected; })
      .def_property_readonly("e_b_std",
                             [](const MethodEstimate& e) {
                               return RefinedStd(e, &RefinementResult::e_b_std);
                             })
      .def_property_readonly("e_d_std",
                             [](const MethodEstimate& e) {
                               return RefinedStd(e, &RefinementResult::e_d_std);
                             })
      .def_property_readonly("e_s_std",
                             [](const MethodEstimate& e) {
                               return RefinedStd(e, &RefinementResult::e_s_std);
                             })
      .def_property_readonly(
          "covariance",
          [](const MethodEstimate& e) -> py::object {
            const RefinementResult* r = Refinement(e);
            if (r == nullptr || !r->usable || r->covariance.size() == 0) {
              return py::none();
            }
            return py::cast(Eigen::MatrixXd(r->covariance));
          })
      .def_property_readonly(
          "e_max_syst_after_m",
          [](const MethodEstimate& e) -> std::optional<double> {
            if (!e.after) return std::nullopt;
            return e.after->e_max_syst_m;
          })
      .def("__repr__", [](const MethodEstimate& e) {
        return "Estimate(method='" + e.method +
               "', e_b=" + FormatDouble(e.e_b) +
               ", e_d=" + FormatDouble(e.e_d) +
               ", usable=" + (e.usable ? "True" : "False") + ")";
      });
}

void BindCalibrationResult(py::module_& m) {
  py::class_<CalibrationResult>(m, "Result", R"(The calibration of one dataset.

``result["refined"]`` is that method's Estimate; ``to_dict()`` is the result
JSON `odocal calibrate --json` writes (format odocal-result/1), as a dict.)")
      .def_readonly("dataset_name", &CalibrationResult::dataset_name)
      .def_readonly("ros_method", &CalibrationResult::ros_method)
      .def_property_readonly(
          "nominal", [](const CalibrationResult& r) { return r.nominal; })
      .def_property_readonly("methods",
                             [](const CalibrationResult& r) {
                               std::vector<std::string> names;
                               for (const MethodEstimate& e : r.estimates) {
                                 names.push_back(e.method);
                               }
                               return names;
                             })
      .def_readonly("estimates", &CalibrationResult::estimates)
      .def_property_readonly(
          "usable",
          [](const CalibrationResult& r) { return r.IsUsable(nullptr); })
      .def_property_readonly("reason",
                             [](const CalibrationResult& r) {
                               std::string reason;
                               r.IsUsable(&reason);
                               return reason;
                             })
      .def_property_readonly(
          "e_max_syst_before_m",
          [](const CalibrationResult& r) -> std::optional<double> {
            if (!r.before) return std::nullopt;
            return r.before->e_max_syst_m;
          })
      .def("__getitem__",
           [](const CalibrationResult& r, const std::string& method) {
             const MethodEstimate* e = r.Find(method);
             if (e == nullptr) throw py::key_error(method);
             return *e;
           })
      .def("__contains__",
           [](const CalibrationResult& r, const std::string& method) {
             return r.Find(method) != nullptr;
           })
      .def(
          "to_json",
          [](const CalibrationResult& r, int indent) {
            return ResultToJson(r, indent);
          },
          py::arg("indent") = 2,
          "The result JSON, as the CLI writes it (without the final "
          "newline); indent=-1 gives the one-line form of batch.")
      .def(
          "to_dict",
          [](const CalibrationResult& r) {
            return JsonLoads(ResultToJson(r, -1));
          },
          "The result JSON as a dict (numbers as the CLI writes them).")
      .def("table",
           &FormatResultTable,
           "The comparison table `odocal calibrate` prints.")
      .def(
          "ros_params",
          [](const CalibrationResult& r, const std::string& method) {
            const std::string name = method.empty() ? r.ros_method : method;
            if (name.empty() || r.Find(name) == nullptr) {
              RaiseUsage("ros_params: no estimate of method \"" + name + "\"");
            }
            std::string yaml, error;
            if (!RosParamsYaml(r, name, &yaml, nullptr, &error)) {
              // The method was estimated but is not usable (the CLI's
              // --ros_params then exits 4).
              Raise(GetExceptions().estimation, "ros_params: " + error);
            }
            return yaml;
          },
          py::arg("method") = "",
          "A ros2_control diff_drive_controller parameter file (YAML) with "
          "the corrected parameters of 'method' (default: ros_method). "
          "Raises UsageError for a method that was not estimated and "
          "EstimationError for one that is not usable.")
      .def("__repr__", [](const CalibrationResult& r) {
        return "Result(dataset='" + r.dataset_name +
               "', methods=" + std::to_string(r.estimates.size()) + ")";
      });
}

}  // namespace

void BindResult(py::module_& m) {
  BindEstimate(m);
  BindCalibrationResult(m);
  py::class_<BatchItem>(
      m, "BatchItem", R"(The outcome of one dataset of calibrate_many().

``ok`` is True when the dataset loaded and every estimate is usable;
otherwise ``error`` is the one-line message `odocal batch` writes. ``result``
is the (possibly partial) Result when the dataset loaded, else None.
``to_dict()`` is the JSONL line of `odocal batch`, as a dict.)")
      .def_readonly("index", &BatchItem::index)
      .def_readonly("path", &BatchItem::input)
      .def_readonly("ok", &BatchItem::ok)
      .def_readonly("error", &BatchItem::error)
      .def_readonly("warnings", &BatchItem::warnings)
      .def_property_readonly("result",
                             [](const BatchItem& item) -> py::object {
                               if (item.result.dataset_format.empty())
                                 return py::none();
                               return py::cast(item.result);
                             })
      .def_property_readonly(
          "exception",
          [](const BatchItem& item) -> py::object {
            if (item.ok) return py::none();
            const bool estimation =
                item.error.rfind("estimation failed: ", 0) == 0;
            PyObject* type =
                estimation ? GetExceptions().estimation : GetExceptions().input;
            return py::reinterpret_borrow<py::object>(type)(item.error);
          },
          "None when ok, else the odocal.Error the item's failure is "
          "(EstimationError or InputError), not raised.")
      .def("to_dict",
           [](const BatchItem& item) { return JsonLoads(item.json_line); })
      .def("__repr__", [](const BatchItem& item) {
        return "BatchItem(index=" + std::to_string(item.index) + ", path='" +
               item.input + "', ok=" + (item.ok ? "True" : "False") + ")";
      });
}

}  // namespace odocal::python
