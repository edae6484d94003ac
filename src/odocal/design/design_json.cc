// DesignResultToJson of odocal/track_design.h: format "odocal-design/1"
// (docs/track_design.md).
#include <string>

#include "nlohmann/json.hpp"
#include "odocal/track_design.h"
#include "odocal/version.h"

namespace odocal {
namespace {

using Json = nlohmann::ordered_json;

// The statistics of one method on one side; null numbers when it failed in
// every trial.
Json MethodStatsJson(const MethodStats& stats, int trials) {
  Json json;
  const bool has_stats = stats.HasStats(trials);
  const auto number = [has_stats](double value) {
    return has_stats ? Json(value) : Json(nullptr);
  };
  json["E_b_rmse"] = number(stats.e_b_rmse);
  json["E_d_rmse"] = number(stats.e_d_rmse);
  json["E_b_bias"] = number(stats.e_b_bias);
  json["E_d_bias"] = number(stats.e_d_bias);
  json["validation_error_m"] = number(stats.validation_error_m);
  json["validation_error_cw_m"] = number(stats.validation_error_cw_m);
  json["validation_error_ccw_m"] = number(stats.validation_error_ccw_m);
  json["failures"] = stats.failures;
  if (stats.failures > 0) json["first_failure"] = stats.first_failure;
  return json;
}

Json SideJson(const SideResult& side, int trials) {
  Json json;
  json["side_m"] = side.side_m;
  json["endpoint_std_m"] = side.endpoint_std_m;
  json["crlb"] = {{"E_b_std", side.crlb.e_b_std},
                  {"E_d_std", side.crlb.e_d_std}};
  Json methods = Json::object();
  for (const MethodStats& stats : side.methods) {
    methods[stats.method] = MethodStatsJson(stats, trials);
  }
  json["methods"] = methods;
  return json;
}

// The study's inputs, in the order of the format.
void AddOptionsJson(const DesignResult& result,
                    const DesignOptions& options,
                    Json* json) {
  (*json)["robot"] = {
      {"wheel_diameter_left_m", options.robot.wheel_diameter_left_m},
      {"wheel_diameter_right_m", options.robot.wheel_diameter_right_m},
      {"wheelbase_m", options.robot.wheelbase_m},
      {"counts_per_rev", options.robot.counts_per_rev}};
  (*json)["speed_mps"] = options.speed_mps;
  (*json)["dt_s"] = options.dt_s;
  (*json)["truth"] = {{"E_b", options.errors.e_b}, {"E_d", options.errors.e_d}};
  (*json)["diameter_model"] = DiameterModelName(options.diameter_model);
  (*json)["runs_per_direction"] = options.runs_per_direction;
  (*json)["noise"] = options.noise.spec;
  (*json)["slip_std"] = options.slip_std;
  (*json)["seed"] = options.seed;
  (*json)["validation_side_m"] = result.validation_side_m;
  (*json)["methods"] = result.methods;
}

}  // namespace

std::string DesignResultToJson(const DesignResult& result,
                               const DesignOptions& options) {
  Json json;
  json["format"] = "odocal-design/1";
  json["odocal_version"] = kVersion;
  json["trials"] = result.trials;
  AddOptionsJson(result, options, &json);
  json["uncalibrated"] = {
      {"validation_error_m", result.uncalibrated.MeanM()},
      {"validation_error_cw_m", result.uncalibrated.cw_m},
      {"validation_error_ccw_m", result.uncalibrated.ccw_m}};
  Json sides = Json::array();
  for (const SideResult& side : result.sides) {
    sides.push_back(SideJson(side, result.trials));
  }
  json["sides"] = sides;
  Json recommended = Json::object();
  for (const auto& [method, side_m] : result.recommended) {
    recommended[method] = side_m;
  }
  json["recommended"] = recommended;
  // Invalid UTF-8 in names or ids is replaced, not thrown on (no exception
  // crosses the API).
  return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace odocal
