// ResultToJson: the result object of CONTRACT (format "odocal-result/1"),
// and ReadResultEstimate, its reader for one estimate.
//
// Numbers are written as nlohmann::json writes doubles (shortest round
// trip; inf and nan become null, since JSON has neither).
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "glog/logging.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/files.h"
#include "odocal/util/fail.h"
#include "odocal/validation.h"
#include "odocal/version.h"

namespace odocal {

using Json = nlohmann::ordered_json;

namespace {

// An empty object with room for 'num_keys' keys: an ordered_json object is
// a vector of its (const key, value) pairs, which grows by doubling and
// copies every key at each growth otherwise. The bytes written are the
// same.
Json ObjectWithRoom(size_t num_keys) {
  Json json = Json::object();
  json.get_ref<Json::object_t&>().reserve(num_keys);
  return json;
}

}  // namespace

// nlohmann::json adapters (found by argument-dependent lookup, hence in
// namespace odocal and named as nlohmann requires) for the blocks that
// appear more than once. Objects are filled key by key and moved into
// place: an initializer list builds a [key, value] array per pair first and
// copies it (callgrind, a batch of the fleet datasets: 3 810 -> 3 146
// allocations per dataset in all).
void to_json(Json& json, const CentreOfGravity& centre) {
  json = ObjectWithRoom(2);
  json["x_m"] = centre.x_m;
  json["y_m"] = centre.y_m;
}

void to_json(Json& json, const SystematicErrorMeasure& measure) {
  json = ObjectWithRoom(3);
  json["cw"] = measure.cw;
  json["ccw"] = measure.ccw;
  json["e_max_syst_m"] = measure.e_max_syst_m;
}

void to_json(Json& json, const RobotParams& robot) {
  json = ObjectWithRoom(4);
  json["wheel_diameter_left_m"] = robot.wheel_diameter_left_m;
  json["wheel_diameter_right_m"] = robot.wheel_diameter_right_m;
  json["wheelbase_m"] = robot.wheelbase_m;
  json["counts_per_rev"] = robot.counts_per_rev;
}

namespace {

// {"E_b", "E_d"[, "E_s"]}: an estimate, a start, a truth or their difference.
Json RatiosToJson(double e_b, double e_d, std::optional<double> e_s) {
  Json json = ObjectWithRoom(3);
  json["E_b"] = e_b;
  json["E_d"] = e_d;
  if (e_s) json["E_s"] = *e_s;
  return json;
}

Json CovarianceToJson(const Eigen::MatrixXd& covariance) {
  Json rows = Json::array();
  for (int i = 0; i < covariance.rows(); ++i) {
    Json row = Json::array();
    for (int j = 0; j < covariance.cols(); ++j) row.push_back(covariance(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The ground truth's sensor mount S = T_b_s and clock offset (CONTRACT,
// "Ground truth from a sensor mounted anywhere"): estimated with their
// stds, or null with the reason; absent for end-pose datasets.
void AddGroundTruthAlignmentToJson(const RefinementResult& r, Json* json) {
  if (r.sensor_mount_estimated) {
    Json mount = Json::object();
    mount["x_m"] = r.sensor_mount.x_m;
    mount["y_m"] = r.sensor_mount.y_m;
    mount["yaw_rad"] = r.sensor_mount.yaw_rad;
    mount["x_m_std"] = r.sensor_mount_std.x_m;
    mount["y_m_std"] = r.sensor_mount_std.y_m;
    mount["yaw_rad_std"] = r.sensor_mount_std.yaw_rad;
    if (r.sensor_mount_covariance.size() > 0) {
      mount["covariance"] = CovarianceToJson(r.sensor_mount_covariance);
    }
    (*json)["sensor_mount"] = std::move(mount);
  } else if (!r.sensor_mount_reason.empty()) {
    (*json)["sensor_mount"] = nullptr;
    (*json)["sensor_mount_reason"] = r.sensor_mount_reason;
  }
  if (r.clock_offset_estimated) {
    (*json)["clock_offset_s"] = r.clock_offset_s;
    (*json)["clock_offset_s_std"] = r.clock_offset_s_std;
  } else if (!r.clock_offset_reason.empty()) {
    (*json)["clock_offset_s"] = r.clock_offset_s;
    (*json)["clock_offset_reason"] = r.clock_offset_reason;
  }
}

// The refinement's fields of an estimate's JSON (CONTRACT).
void AddRefinementToJson(const RefinementRecord& record, Json* json) {
  const RefinementResult& r = record.result;
  if (r.usable) {
    (*json)["E_b_std"] = r.e_b_std;
    (*json)["E_d_std"] = r.e_d_std;
    if (r.estimated_scale) (*json)["E_s_std"] = r.e_s_std;
    if (r.covariance.size() > 0) {
      (*json)["covariance"] = CovarianceToJson(r.covariance);
    }
  }
  (*json)["final_cost"] = r.final_cost;
  (*json)["iterations"] = r.iterations;
  (*json)["ambiguous"] = r.ambiguous;
  if (r.has_runner_up) {
    Json runner_up =
        RatiosToJson(r.runner_up.e_b,
                     r.runner_up.e_d,
                     r.estimated_scale ? std::optional<double>(r.runner_up.e_s)
                                       : std::nullopt);
    runner_up["final_cost"] = r.runner_up.cost;
    (*json)["runner_up"] = std::move(runner_up);
  }
  (*json)["start"] =
      RatiosToJson(record.start.e_b, record.start.e_d, std::nullopt);
  if (!r.message.empty()) (*json)["solver_message"] = r.message;
  if (r.fit_tested) {  // Goodness of fit with the stated noise.
    (*json)["chi_square"] = r.chi_square;
    (*json)["chi_square_quantile"] = r.chi_square_quantile;
  }
  AddGroundTruthAlignmentToJson(r, json);
}

// What a relative-motions refinement adds (docs/methods.md, "Relative
// motions"): the intervals and outliers, the noise of the inliers, E_b and
// E_d null where the motions do not observe them, the gyro bias of a
// yaw-only sensor, and the closed-form start beside the refinement.
void AddRelativeMotionsToJson(const RefinementResult& r, Json* json) {
  Json& out = *json;
  if (!r.e_b_observable) {
    out["E_b"] = nullptr;
    out.erase("E_b_std");
  }
  out["E_b_observable"] = r.e_b_observable;
  if (!r.e_b_reason.empty()) out["E_b_reason"] = r.e_b_reason;
  if (!r.e_d_observable) {
    out["E_d"] = nullptr;
    out.erase("E_d_std");
  }
  out["E_d_observable"] = r.e_d_observable;
  if (!r.e_d_reason.empty()) out["E_d_reason"] = r.e_d_reason;
  // Absolute lengths only where the scale (and for b the axle, for the
  // diameters E_d) is observed.
  if (!r.estimated_scale || !r.e_b_observable) out["wheelbase_m"] = nullptr;
  if (!r.estimated_scale || !r.e_d_observable) {
    out["wheel_diameter_left_m"] = nullptr;
    out["wheel_diameter_right_m"] = nullptr;
  }
  out["num_intervals"] = r.num_intervals;
  out["num_outliers"] = r.num_outliers;
  if (r.usable) {
    if (r.segment_position_std_m > 0.0) {
      out["motion_position_std_m"] = r.segment_position_std_m;
    }
    out["motion_yaw_std_rad"] = r.segment_yaw_std_rad;
  }
  if (r.gyro_bias_estimated) {
    out["gyro_bias_rad_s"] = r.gyro_bias_rad_s;
    out["gyro_bias_rad_s_std"] = r.gyro_bias_rad_s_std;
  }
  if (r.closed_form_usable) {
    Json closed = Json{{"E_b", r.closed_form.e_b},
                       {"E_d", r.closed_form.e_d},
                       {"E_s", r.closed_form.e_s}};
    if (r.gyro_bias_estimated) {
      closed["E_s"] = nullptr;
      closed["gyro_bias_rad_s"] = r.closed_form_gyro_bias_rad_s;
    } else {
      const SensorMount& m = r.closed_form_sensor_mount;
      closed["sensor_mount"] =
          Json{{"x_m", m.x_m}, {"y_m", m.y_m}, {"yaw_rad", m.yaw_rad}};
    }
    out["closed_form"] = closed;
  } else {
    out["closed_form"] = nullptr;
    out["closed_form_reason"] = r.closed_form_reason;
  }
}

Json EstimateToJson(const MethodEstimate& estimate,
                    const CalibrationResult& result) {
  const std::optional<double> e_s = estimate.EstimatedScale();
  Json json = RatiosToJson(estimate.e_b, estimate.e_d, e_s);
  // The keys of a UMBmark estimate, refined or closed-form (at most 23; the
  // other experiments' may grow the vector as before).
  json.get_ref<Json::object_t&>().reserve(24);
  if (estimate.refinement &&
      (result.type == ExperimentType::kTrajectories ||
       result.type == ExperimentType::kRelativeMotions)) {
    // Whether the data could separate E_s from E_b (docs/refinement.md).
    const RefinementResult& r = estimate.refinement->result;
    if (!e_s) json["E_s"] = nullptr;
    json["E_s_observable"] = r.e_s_observable;
    if (!r.e_s_reason.empty()) json["E_s_reason"] = r.e_s_reason;
    if (!r.weak_direction.empty()) json["weak_direction"] = r.weak_direction;
  }
  if (estimate.closed_form) {
    json["alpha_rad"] = estimate.closed_form->alpha_rad;
    json["beta_rad"] = estimate.closed_form->beta_rad;
    // null when beta = 0 (a straight side: R is infinite).
    json["radius_m"] = estimate.closed_form->radius_m;
  }
  json["wheelbase_m"] = estimate.corrected.wheelbase_m;
  json["wheel_diameter_left_m"] = estimate.corrected.wheel_diameter_left_m;
  json["wheel_diameter_right_m"] = estimate.corrected.wheel_diameter_right_m;
  if (estimate.refinement) {
    AddRefinementToJson(*estimate.refinement, &json);
    if (result.type == ExperimentType::kRelativeMotions) {
      AddRelativeMotionsToJson(estimate.refinement->result, &json);
    }
  }
  json["usable"] = estimate.usable;
  if (!estimate.reason.empty()) json["reason"] = estimate.reason;
  if (estimate.after) {
    json["e_max_syst_after_m"] = estimate.after->e_max_syst_m;
    json["residual_errors_after"] = *estimate.after;
  }
  if (result.has_truth) {
    json["error"] = RatiosToJson(
        estimate.e_b - result.truth.e_b,
        estimate.e_d - result.truth.e_d,
        e_s ? std::optional<double>(*e_s - result.truth.e_s) : std::nullopt);
  }
  return json;
}

void AddReturnErrorsToJson(const ReturnErrors& errors, Json* json) {
  Json& return_errors = (*json)["return_errors"];
  return_errors = ObjectWithRoom(2);
  return_errors["cw"] = CentreOfGravity{errors.x_cw_m, errors.y_cw_m};
  return_errors["ccw"] = CentreOfGravity{errors.x_ccw_m, errors.y_ccw_m};
  Json per_run = Json::array();
  per_run.get_ref<Json::array_t&>().reserve(errors.runs.size());
  for (const RunReturnError& run : errors.runs) {
    Json entry = ObjectWithRoom(4);
    entry["id"] = run.id;
    entry["direction"] = DirectionName(run.direction);
    entry["x_m"] = run.x_m;
    entry["y_m"] = run.y_m;
    per_run.push_back(std::move(entry));
  }
  (*json)["run_return_errors"] = std::move(per_run);
}

}  // namespace

std::string ResultToJson(const CalibrationResult& result, int indent) {
  Json json = ObjectWithRoom(16);
  json["format"] = "odocal-result/1";
  json["odocal_version"] = kVersion;
  json["dataset"] = result.dataset_name;
  json["nominal"] = result.nominal;
  json["experiment"] = ExperimentTypeName(result.type);
  if (result.type == ExperimentType::kUmbmark) json["side_m"] = result.side_m;
  Json& runs = json["runs"];
  runs = ObjectWithRoom(3);
  runs["cw"] = result.num_cw;
  runs["ccw"] = result.num_ccw;
  runs["trajectories"] = result.num_trajectories;
  if (result.return_errors) AddReturnErrorsToJson(*result.return_errors, &json);
  if (result.before) {
    json["e_max_syst_before_m"] = result.before->e_max_syst_m;
  }
  Json estimates = ObjectWithRoom(result.estimates.size());
  for (const MethodEstimate& estimate : result.estimates) {
    estimates[estimate.method] = EstimateToJson(estimate, result);
  }
  json["estimates"] = std::move(estimates);
  if (!result.ros_method.empty()) json["ros_method"] = result.ros_method;
  if (!result.warnings.empty()) json["warnings"] = result.warnings;
  if (result.has_truth) {
    Json truth =
        RatiosToJson(result.truth.e_b, result.truth.e_d, result.truth.e_s);
    truth["diameter_model"] = DiameterModelName(result.truth_model);
    json["truth"] = std::move(truth);
  }
  // Invalid UTF-8 in names or ids is replaced, not thrown on (no exception
  // crosses the API).
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

// ReadResultEstimate: the reader of what ResultToJson writes, for one
// estimate (what `odocal validate` applies).
namespace {

using internal::Fail;

// A number in [kMinCalibrationRatio, kMaxCalibrationRatio] at
// estimate[key], or false with the key named.
bool ReadRatio(const nlohmann::json& estimate,
               const std::string& prefix,
               const char* key,
               bool null_is_one,
               double* value,
               std::string* error) {
  const auto it = estimate.find(key);
  if (null_is_one && (it == estimate.end() || it->is_null())) {
    *value = 1.0;
    return true;
  }
  const std::string range = "[" + FormatDouble(kMinCalibrationRatio) + ", " +
                            FormatDouble(kMaxCalibrationRatio) + "]";
  if (it == estimate.end() || !it->is_number()) {
    return Fail(error, prefix + key + ": expected a number in " + range);
  }
  const double number = it->get<double>();
  if (!(number >= kMinCalibrationRatio && number <= kMaxCalibrationRatio)) {
    return Fail(error,
                prefix + key + ": " + FormatDouble(number) + " is outside " +
                    range +
                    " (a ratio of actual to nominal; no real robot is that "
                    "far off)");
  }
  *value = number;
  return true;
}

bool IsFinite(const nlohmann::json& value) {
  return value.is_number() && std::isfinite(value.get<double>());
}

// The estimate's ground-truth alignment: its sensor_mount {x_m, y_m,
// yaw_rad} (absent or null: the identity), clock_offset_s (absent: 0) and
// a yaw-only sensor's gyro_bias_rad_s (absent or null: 0).
bool ReadAlignment(const nlohmann::json& estimate,
                   const std::string& prefix,
                   ResultEstimate* out,
                   std::string* error) {
  const auto mount = estimate.find("sensor_mount");
  if (mount != estimate.end() && !mount->is_null()) {
    Pose2& sensor_mount = out->calibration.sensor_mount;
    double* fields[3] = {
        &sensor_mount.x_m, &sensor_mount.y_m, &sensor_mount.yaw_rad};
    const char* names[3] = {"x_m", "y_m", "yaw_rad"};
    for (int i = 0; i < 3; ++i) {
      const auto it = mount->is_object() ? mount->find(names[i]) : mount->end();
      if (it == mount->end() || !IsFinite(*it)) {
        return Fail(
            error,
            prefix + "sensor_mount." + names[i] + ": expected a finite number");
      }
      *fields[i] = it->get<double>();
    }
  }
  const auto bias = estimate.find("gyro_bias_rad_s");
  if (bias != estimate.end() && !bias->is_null()) {
    if (!IsFinite(*bias)) {
      return Fail(error, prefix + "gyro_bias_rad_s: expected a finite number");
    }
    out->calibration.gyro_bias_rad_s = bias->get<double>();
  }
  const auto clock = estimate.find("clock_offset_s");
  if (clock != estimate.end()) {
    if (!IsFinite(*clock)) {
      return Fail(error, prefix + "clock_offset_s: expected a finite number");
    }
    out->clock_offset_s = clock->get<double>();
  }
  return true;
}

}  // namespace

bool ReadResultEstimate(const std::string& path,
                        const std::string& method,
                        ResultEstimate* estimate,
                        std::string* error) {
  CHECK(estimate != nullptr) << "ReadResultEstimate: null estimate";
  *estimate = ResultEstimate();
  // The one open of user files (odocal/files.h): a FIFO or /dev/zero is
  // refused before a byte is read, a file over 16 MiB from its size.
  std::string text;
  std::string read_error;
  if (!ReadInputFile(path, kMaxResultJsonBytes, &text, &read_error)) {
    return Fail(error, read_error);
  }
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    return Fail(error, path + ": not a JSON object");
  }
  if (json.value("format", "") != "odocal-result/1") {
    return Fail(error,
                path +
                    ": format: expected \"odocal-result/1\" (the output "
                    "of calibrate --json)");
  }
  const auto estimates = json.find("estimates");
  if (estimates == json.end() || !estimates->is_object()) {
    return Fail(error, path + ": estimates: missing");
  }
  estimate->method = method;
  if (estimate->method.empty()) {
    const auto ros = json.find("ros_method");
    estimate->method = ros != json.end() && ros->is_string()
                           ? ros->get<std::string>()
                           : "refined";
  }
  const auto chosen = estimates->find(estimate->method);
  if (chosen == estimates->end() || !chosen->is_object()) {
    return Fail(error, path + ": estimates." + estimate->method + ": missing");
  }
  const std::string prefix = path + ": estimates." + estimate->method + ".";
  ErrorParams& errors = estimate->calibration.errors;
  return ReadRatio(*chosen, prefix, "E_b", false, &errors.e_b, error) &&
         ReadRatio(*chosen, prefix, "E_d", false, &errors.e_d, error) &&
         ReadRatio(*chosen, prefix, "E_s", true, &errors.e_s, error) &&
         ReadAlignment(*chosen, prefix, estimate, error);
}

}  // namespace odocal
