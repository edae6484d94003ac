#include "odocal/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "glog/logging.h"
#include "nlohmann/json.hpp"

namespace odocal {
namespace {

using Json = nlohmann::ordered_json;

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// JSON number, or null when not finite (JSON has no inf/nan).
Json Number(double value) {
  if (!std::isfinite(value)) return Json(nullptr);
  return Json(value);
}

Json CentreToJson(const CentreOfGravity& centre) {
  Json json = Json::object();
  json["x_m"] = Number(centre.x_m);
  json["y_m"] = Number(centre.y_m);
  return json;
}

Json MeasureToJson(const SystematicErrorMeasure& measure) {
  Json json = Json::object();
  json["cw"] = CentreToJson(measure.cw);
  json["ccw"] = CentreToJson(measure.ccw);
  json["e_max_syst_m"] = Number(measure.e_max_syst_m);
  return json;
}

// The refinement's fields of an estimate's JSON (CONTRACT).
void AddRefinementToJson(const RefinementRecord& record, Json* json) {
  const RefinementResult& r = record.result;
  if (r.usable) {
    (*json)["E_b_std"] = Number(r.e_b_std);
    (*json)["E_d_std"] = Number(r.e_d_std);
    if (r.estimated_scale) (*json)["E_s_std"] = Number(r.e_s_std);
    Json rows = Json::array();
    for (int i = 0; i < r.covariance.rows(); ++i) {
      Json row = Json::array();
      for (int j = 0; j < r.covariance.cols(); ++j) {
        row.push_back(Number(r.covariance(i, j)));
      }
      rows.push_back(row);
    }
    if (r.covariance.size() > 0) (*json)["covariance"] = rows;
  }
  (*json)["final_cost"] = Number(r.final_cost);
  (*json)["iterations"] = r.iterations;
  (*json)["ambiguous"] = r.ambiguous;
  if (r.has_runner_up) {
    Json runner_up = Json::object();
    runner_up["E_b"] = Number(r.runner_up.e_b);
    runner_up["E_d"] = Number(r.runner_up.e_d);
    if (r.estimated_scale) runner_up["E_s"] = Number(r.runner_up.e_s);
    runner_up["final_cost"] = Number(r.runner_up.cost);
    (*json)["runner_up"] = runner_up;
  }
  Json start = Json::object();
  start["E_b"] = Number(record.start.e_b);
  start["E_d"] = Number(record.start.e_d);
  (*json)["start"] = start;
  if (!r.message.empty()) (*json)["solver_message"] = r.message;
}

Json EstimateToJson(const MethodEstimate& estimate,
                    const CalibrationResult& result) {
  Json json = Json::object();
  const std::optional<double> e_s = estimate.EstimatedScale();
  json["E_b"] = Number(estimate.e_b);
  json["E_d"] = Number(estimate.e_d);
  if (e_s) json["E_s"] = Number(*e_s);
  if (estimate.closed_form) {
    json["alpha_rad"] = Number(estimate.closed_form->alpha_rad);
    json["beta_rad"] = Number(estimate.closed_form->beta_rad);
    // null when beta = 0 (a straight side: R is infinite).
    json["radius_m"] = Number(estimate.closed_form->radius_m);
  }
  json["wheelbase_m"] = Number(estimate.corrected.wheelbase_m);
  json["wheel_diameter_left_m"] =
      Number(estimate.corrected.wheel_diameter_left_m);
  json["wheel_diameter_right_m"] =
      Number(estimate.corrected.wheel_diameter_right_m);
  if (estimate.refinement) AddRefinementToJson(*estimate.refinement, &json);
  json["usable"] = estimate.usable;
  if (!estimate.reason.empty()) json["reason"] = estimate.reason;
  if (estimate.after) {
    json["e_max_syst_after_m"] = Number(estimate.after->e_max_syst_m);
    json["residual_errors_after"] = MeasureToJson(*estimate.after);
  }
  if (result.has_truth) {
    Json error = Json::object();
    error["E_b"] = Number(estimate.e_b - result.truth.e_b);
    error["E_d"] = Number(estimate.e_d - result.truth.e_d);
    if (e_s) error["E_s"] = Number(*e_s - result.truth.e_s);
    json["error"] = error;
  }
  return json;
}

// Shortest decimal that reads back to the same double.
std::string ShortestDouble(double value) {
  char buffer[64];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::string text = buffer;
  // Keep YAML floats recognisable as floats.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string Signed(double value) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%+.3e", value);
  return buffer;
}

std::string Pad(const std::string& text, size_t width) {
  if (text.size() >= width) return text + " ";
  return text + std::string(width - text.size(), ' ');
}

std::string PadLeft(const std::string& text, size_t width) {
  if (text.size() >= width) return " " + text;
  return std::string(width - text.size(), ' ') + text;
}

// The refinement's std (and E_s) after its table row, or "".
std::string RefinementTableNote(const RefinementResult& r) {
  std::ostringstream out;
  if (r.usable) {
    out << "  E_b +- " << Fixed(r.e_b_std, 8) << ", E_d +- "
        << Fixed(r.e_d_std, 8);
  }
  if (r.estimated_scale) {
    out << ", E_s = " << Fixed(r.e_s, 8);
    if (r.usable) out << " +- " << Fixed(r.e_s_std, 8);
  }
  return out.str();
}

// A warning line when the refinement found a second minimum that explains
// the data equally well, or "".
std::string AmbiguityWarning(const std::string& method,
                             const RefinementResult& r) {
  if (!r.ambiguous || !r.has_runner_up) return "";
  return "  WARNING: " + method +
         " is ambiguous: a second minimum E_b = " + Fixed(r.runner_up.e_b, 8) +
         ", E_d = " + Fixed(r.runner_up.e_d, 8) + " (cost " +
         ShortestDouble(r.runner_up.cost) + " vs " +
         ShortestDouble(r.final_cost) +
         ") explains the data equally well within the noise\n";
}

}  // namespace

bool CalibrationOptions::IsValid(std::string* error) const {
  for (const std::string& method : methods) {
    if (!IsKnownMethod(method)) {
      return Fail(error, "unknown method \"" + method + "\"");
    }
  }
  if (!ros_method.empty()) {
    if (!IsKnownMethod(ros_method)) {
      return Fail(error, "unknown ros method \"" + ros_method + "\"");
    }
    if (!methods.empty() &&
        std::find(methods.begin(), methods.end(), ros_method) ==
            methods.end()) {
      return Fail(error,
                  "ros method \"" + ros_method + "\" is not among the methods");
    }
  }
  return true;
}

const MethodEstimate* CalibrationResult::Find(const std::string& method) const {
  for (const MethodEstimate& estimate : estimates) {
    if (estimate.method == method) return &estimate;
  }
  return nullptr;
}

bool Calibrate(const Dataset& dataset,
               const CalibrationOptions& options,
               CalibrationResult* result,
               std::string* error) {
  if (result == nullptr) return Fail(error, "Calibrate: null result");
  if (!options.IsValid(error)) return false;
  std::string robot_error;
  if (!dataset.robot.IsValid(&robot_error)) {
    return Fail(error, "robot: " + robot_error);
  }

  CalibrationResult out;
  out.dataset_name = dataset.name;
  out.dataset_format = dataset.format;
  out.nominal = dataset.robot;
  out.type = dataset.type;
  out.side_m = dataset.side_m;
  for (const DatasetRun& run : dataset.runs) {
    if (run.direction == Direction::kCw) {
      ++out.num_cw;
    } else if (run.direction == Direction::kCcw) {
      ++out.num_ccw;
    } else {
      ++out.num_trajectories;
    }
  }
  out.has_truth = dataset.has_truth;
  out.truth = dataset.truth;
  out.truth_model = dataset.truth_model;

  const MethodInputs inputs = PrepareMethodInputs(dataset);
  if (inputs.return_errors) {
    out.before = MeasureFromReturnErrors(*inputs.return_errors);
    out.return_errors = inputs.return_errors;
  }

  const std::vector<std::string> methods =
      options.methods.empty() ? SupportedMethods(dataset) : options.methods;
  if (methods.empty()) {
    *result = std::move(out);
    return Fail(error,
                "no method can calibrate this dataset: " +
                    (inputs.no_return_errors_reason.empty()
                         ? std::string("it has no UMBmark runs")
                         : inputs.no_return_errors_reason));
  }

  std::string first_failure;
  for (const std::string& name : methods) {
    Method method;
    CHECK(ParseMethod(name, &method)) << "IsValid() admits known names only";
    MethodEstimate estimate = Estimate(method, inputs, options.refinement);
    if (estimate.usable && out.return_errors) {
      // Borenstein's measure of the residual end errors: measured end minus
      // the end the corrected robot integrates from each run's counts.
      ReturnErrors after;
      if (ComputeReturnErrors(dataset, estimate.corrected, &after, nullptr)) {
        estimate.after = MeasureFromReturnErrors(after);
      }
    }
    if (!estimate.usable && first_failure.empty()) {
      first_failure = name + ": " + estimate.reason;
    }
    out.estimates.push_back(std::move(estimate));
  }

  if (!options.ros_method.empty()) {
    out.ros_method = options.ros_method;
  } else if (out.Find("refined") != nullptr) {
    out.ros_method = "refined";
  } else if (out.Find("umbmark") != nullptr) {
    out.ros_method = "umbmark";
  }

  *result = std::move(out);
  if (!first_failure.empty()) return Fail(error, first_failure);
  return true;
}

std::string ResultToJson(const CalibrationResult& result, int indent) {
  Json json = Json::object();
  json["format"] = "odocal-result/1";
  json["dataset"] = result.dataset_name;
  Json nominal = Json::object();
  nominal["wheel_diameter_left_m"] =
      Number(result.nominal.wheel_diameter_left_m);
  nominal["wheel_diameter_right_m"] =
      Number(result.nominal.wheel_diameter_right_m);
  nominal["wheelbase_m"] = Number(result.nominal.wheelbase_m);
  nominal["counts_per_rev"] = Number(result.nominal.counts_per_rev);
  json["nominal"] = nominal;
  json["experiment"] = ExperimentTypeName(result.type);
  if (result.type == ExperimentType::kUmbmark) {
    json["side_m"] = Number(result.side_m);
  }
  Json runs = Json::object();
  runs["cw"] = result.num_cw;
  runs["ccw"] = result.num_ccw;
  runs["trajectories"] = result.num_trajectories;
  json["runs"] = runs;
  if (result.return_errors) {
    const ReturnErrors& errors = *result.return_errors;
    Json centres = Json::object();
    centres["cw"] = CentreToJson({errors.x_cw_m, errors.y_cw_m});
    centres["ccw"] = CentreToJson({errors.x_ccw_m, errors.y_ccw_m});
    json["return_errors"] = centres;
    Json per_run = Json::array();
    for (const RunReturnError& run : errors.runs) {
      Json entry = Json::object();
      entry["id"] = run.id;
      entry["direction"] = DirectionName(run.direction);
      entry["x_m"] = Number(run.x_m);
      entry["y_m"] = Number(run.y_m);
      per_run.push_back(entry);
    }
    json["run_return_errors"] = per_run;
  }
  if (result.before) {
    json["e_max_syst_before_m"] = Number(result.before->e_max_syst_m);
  }
  Json estimates = Json::object();
  for (const MethodEstimate& estimate : result.estimates) {
    estimates[estimate.method] = EstimateToJson(estimate, result);
  }
  json["estimates"] = estimates;
  if (!result.ros_method.empty()) json["ros_method"] = result.ros_method;
  if (result.has_truth) {
    Json truth = Json::object();
    truth["E_b"] = Number(result.truth.e_b);
    truth["E_d"] = Number(result.truth.e_d);
    truth["E_s"] = Number(result.truth.e_s);
    truth["diameter_model"] = DiameterModelName(result.truth_model);
    json["truth"] = truth;
  }
  // Invalid UTF-8 in names or ids is replaced, not thrown on (no exception
  // crosses the API).
  return json.dump(
      indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string RosParamsYaml(const CalibrationResult& result,
                          const std::string& method,
                          std::string* warning) {
  if (warning != nullptr) warning->clear();
  const MethodEstimate* estimate = result.Find(method);
  if (estimate == nullptr) {
    if (warning != nullptr) {
      *warning = "method \"" + method + "\" is not in the result";
    }
    return "";
  }
  const double d_a_m = result.nominal.MeanDiameterM();
  // b = E_b b_n: the separation multiplier is E_b itself.
  const double separation_multiplier = estimate->e_b;
  const double left_multiplier =
      estimate->corrected.wheel_diameter_left_m / d_a_m;
  const double right_multiplier =
      estimate->corrected.wheel_diameter_right_m / d_a_m;
  std::string outside;
  const struct {
    const char* name;
    double value;
  } multipliers[] = {{"wheel_separation_multiplier", separation_multiplier},
                     {"left_wheel_radius_multiplier", left_multiplier},
                     {"right_wheel_radius_multiplier", right_multiplier}};
  for (const auto& multiplier : multipliers) {
    if (!(multiplier.value >= 0.5 && multiplier.value <= 1.5)) {
      outside += (outside.empty() ? "" : ", ") + std::string(multiplier.name) +
                 " = " + ShortestDouble(multiplier.value);
    }
  }
  if (!outside.empty() && warning != nullptr) {
    *warning = method + ": " + outside +
               " outside [0.5, 1.5]: check the nominal parameters and the "
               "measurements before using these values";
  }
  std::ostringstream yaml;
  yaml << "# ros2_control diff_drive_controller parameters written by odocal "
          "calibrate.\n"
       << "# Dataset: " << result.dataset_name << "; method: " << method
       << " (E_b = " << ShortestDouble(estimate->e_b)
       << ", E_d = " << ShortestDouble(estimate->e_d) << ").\n"
       << "# Corrected: wheelbase "
       << ShortestDouble(estimate->corrected.wheelbase_m) << " m, left wheel "
       << ShortestDouble(estimate->corrected.wheel_diameter_left_m)
       << " m, right wheel "
       << ShortestDouble(estimate->corrected.wheel_diameter_right_m)
       << " m (diameters).\n"
       << "# Rename the top-level key to your controller's name.\n"
       << "diff_drive_controller:\n"
       << "  ros__parameters:\n"
       << "    wheel_separation: " << ShortestDouble(result.nominal.wheelbase_m)
       << "\n"
       << "    wheel_radius: " << ShortestDouble(0.5 * d_a_m) << "\n"
       << "    wheel_separation_multiplier: "
       << ShortestDouble(separation_multiplier) << "\n"
       << "    left_wheel_radius_multiplier: "
       << ShortestDouble(left_multiplier) << "\n"
       << "    right_wheel_radius_multiplier: "
       << ShortestDouble(right_multiplier) << "\n";
  return yaml.str();
}

std::string FormatResultTable(const CalibrationResult& result) {
  std::ostringstream out;
  out << "dataset " << result.dataset_name;
  if (!result.dataset_format.empty())
    out << " (" << result.dataset_format << ")";
  out << ": " << result.num_cw << " CW + " << result.num_ccw << " CCW runs";
  if (result.num_trajectories > 0) {
    out << ", " << result.num_trajectories << " trajectories";
  }
  if (result.type == ExperimentType::kUmbmark) {
    out << ", side " << ShortestDouble(result.side_m) << " m";
  }
  out << "\n";
  out << "nominal: b = " << ShortestDouble(result.nominal.wheelbase_m)
      << " m, D_L = " << ShortestDouble(result.nominal.wheel_diameter_left_m)
      << " m, D_R = " << ShortestDouble(result.nominal.wheel_diameter_right_m)
      << " m, " << ShortestDouble(result.nominal.counts_per_rev)
      << " counts/rev\n";
  if (result.return_errors) {
    const ReturnErrors& e = *result.return_errors;
    out << "return errors (centre of gravity): CW x = " << Fixed(e.x_cw_m, 6)
        << " m, y = " << Fixed(e.y_cw_m, 6)
        << " m; CCW x = " << Fixed(e.x_ccw_m, 6)
        << " m, y = " << Fixed(e.y_ccw_m, 6) << " m\n";
  }
  if (result.before) {
    out << "E_max,syst before correction: "
        << Fixed(result.before->e_max_syst_m, 6) << " m\n";
  }
  out << "\n";

  const std::vector<std::pair<std::string, size_t>> columns = {
      {"method", 12},
      {"E_b", 12},
      {"E_d", 12},
      {"wheelbase_m", 12},
      {"D_L_m", 12},
      {"D_R_m", 12},
      {"E_max_after_m", 14}};
  for (size_t i = 0; i < columns.size(); ++i) {
    out << (i == 0 ? Pad(columns[i].first, columns[i].second)
                   : PadLeft(columns[i].first, columns[i].second));
  }
  if (result.has_truth)
    out << PadLeft("E_b-truth", 12) << PadLeft("E_d-truth", 12);
  out << "\n";
  for (const MethodEstimate& estimate : result.estimates) {
    out << Pad(estimate.method, 12);
    if (!estimate.usable) {
      out << " failed: " << estimate.reason << "\n";
      continue;
    }
    out << PadLeft(Fixed(estimate.e_b, 8), 12)
        << PadLeft(Fixed(estimate.e_d, 8), 12)
        << PadLeft(Fixed(estimate.corrected.wheelbase_m, 7), 12)
        << PadLeft(Fixed(estimate.corrected.wheel_diameter_left_m, 7), 12)
        << PadLeft(Fixed(estimate.corrected.wheel_diameter_right_m, 7), 12)
        << PadLeft(estimate.after ? Fixed(estimate.after->e_max_syst_m, 6)
                                  : std::string("-"),
                   14);
    if (result.has_truth) {
      out << PadLeft(Signed(estimate.e_b - result.truth.e_b), 12)
          << PadLeft(Signed(estimate.e_d - result.truth.e_d), 12);
    }
    if (estimate.refinement) {
      out << RefinementTableNote(estimate.refinement->result);
    }
    out << "\n";
    if (estimate.refinement) {
      out << AmbiguityWarning(estimate.method, estimate.refinement->result);
    }
  }
  if (result.has_truth) {
    const RobotParams actual =
        ApplyErrors(result.nominal, result.truth, result.truth_model);
    out << Pad("truth", 12) << PadLeft(Fixed(result.truth.e_b, 8), 12)
        << PadLeft(Fixed(result.truth.e_d, 8), 12)
        << PadLeft(Fixed(actual.wheelbase_m, 7), 12)
        << PadLeft(Fixed(actual.wheel_diameter_left_m, 7), 12)
        << PadLeft(Fixed(actual.wheel_diameter_right_m, 7), 12) << "  ("
        << DiameterModelName(result.truth_model) << " model";
    if (result.truth.e_s != 1.0) {
      out << ", E_s = " << ShortestDouble(result.truth.e_s);
    }
    out << ")\n";
  }
  return out.str();
}

}  // namespace odocal
