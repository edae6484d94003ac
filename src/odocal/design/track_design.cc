// DesignOptions, RecommendSides and DesignTrack of odocal/track_design.h:
// the study itself. Its pieces live beside it: noise_model.cc,
// cramer_rao.cc, validation.cc, monte_carlo.cc (the trials), design_json.cc
// and design_report.cc (the outputs).
#include "odocal/track_design.h"

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/design/input_checks.h"
#include "odocal/design/monte_carlo.h"
#include "odocal/methods.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

using internal::Fail;
using internal::IsPositiveFinite;

bool CheckSides(const std::vector<double>& sides_m, std::string* error) {
  if (sides_m.empty()) return Fail(error, "sides_m: no side given");
  std::set<double> seen;
  for (double side_m : sides_m) {
    if (!IsPositiveFinite(side_m)) {
      return Fail(error, "sides_m: every side must be > 0");
    }
    if (!seen.insert(side_m).second) {
      return Fail(error, "sides_m: a side is given twice");
    }
  }
  return true;
}

bool CheckMethods(const std::vector<std::string>& methods, std::string* error) {
  std::set<std::string> unique;
  for (const std::string& method : methods) {
    if (!IsKnownMethod(method)) {
      return Fail(error, "methods: unknown method \"" + method + "\"");
    }
    if (!unique.insert(method).second) {
      return Fail(error, "methods: \"" + method + "\" given twice");
    }
  }
  return true;
}

// Each side and the validation square must simulate (the limits of
// SimulateUmbmark).
bool CheckSquaresSimulate(const DesignOptions& options, std::string* error) {
  SimulationOptions sim;
  sim.nominal = options.robot;
  sim.errors = options.errors;
  sim.runs_per_direction = options.runs_per_direction;
  sim.speed_mps = options.speed_mps;
  sim.dt_s = options.dt_s;
  for (double side_m : options.sides_m) {
    sim.side_m = side_m;
    if (!sim.IsValid(error)) return false;
  }
  sim.side_m = options.validation_side_m;
  std::string sim_error;
  if (!sim.IsValid(&sim_error)) {
    return Fail(error, "validation square: " + sim_error);
  }
  return true;
}

}  // namespace

bool DesignOptions::IsValid(std::string* error) const {
  std::string robot_error;
  if (!robot.IsValid(&robot_error)) return Fail(error, "robot: " + robot_error);
  if (!IsPositiveFinite(speed_mps))
    return Fail(error, "speed_mps: must be > 0");
  if (!IsPositiveFinite(dt_s)) return Fail(error, "dt_s: must be > 0");
  if (!CheckSides(sides_m, error)) return false;
  if (runs_per_direction < 1) {
    return Fail(error, "runs_per_direction: must be >= 1");
  }
  if (!IsPositiveFinite(errors.e_b)) return Fail(error, "e_b: must be > 0");
  if (!IsPositiveFinite(errors.e_d)) return Fail(error, "e_d: must be > 0");
  if (!IsPositiveFinite(errors.e_s)) return Fail(error, "e_s: must be > 0");
  if (!noise.IsValid(error)) return false;
  if (!(slip_std >= 0.0) || !std::isfinite(slip_std)) {
    return Fail(error, "slip_std: must be a finite number >= 0");
  }
  if (trials < 1) return Fail(error, "trials: must be >= 1");
  if (!CheckMethods(methods, error)) return false;
  if (!IsPositiveFinite(validation_side_m)) {
    return Fail(error, "validation_side_m: must be > 0");
  }
  if (jobs < 1) return Fail(error, "jobs: must be >= 1");
  return CheckSquaresSimulate(*this, error);
}

std::vector<std::pair<std::string, double>> RecommendSides(
    const std::vector<std::string>& methods,
    const std::vector<SideResult>& sides,
    int trials) {
  std::vector<std::pair<std::string, double>> recommended;
  for (size_t m = 0; m < methods.size(); ++m) {
    const SideResult* best = nullptr;
    const MethodStats* best_stats = nullptr;
    for (const SideResult& side : sides) {
      if (m >= side.methods.size()) continue;
      const MethodStats& stats = side.methods[m];
      if (!stats.HasStats(trials)) continue;
      if (best == nullptr ||
          stats.validation_error_m < best_stats->validation_error_m ||
          (stats.validation_error_m == best_stats->validation_error_m &&
           side.side_m < best->side_m)) {
        best = &side;
        best_stats = &stats;
      }
    }
    if (best != nullptr) recommended.emplace_back(methods[m], best->side_m);
  }
  return recommended;
}

bool DesignTrack(const DesignOptions& options,
                 DesignResult* result,
                 std::string* error,
                 const DesignProgress& progress) {
  CHECK(result != nullptr);
  if (!options.IsValid(error)) return false;
  DesignResult out;
  out.trials = options.trials;
  out.validation_side_m = options.validation_side_m;
  out.methods = options.methods.empty() ? KnownMethodNames() : options.methods;
  std::vector<Method> methods(out.methods.size());
  for (size_t m = 0; m < out.methods.size(); ++m) {
    CHECK(ParseMethod(out.methods[m], &methods[m]))
        << out.methods[m] << " passed DesignOptions::IsValid";
  }
  if (!ComputeValidationError(options.robot,
                              options.errors,
                              options.diameter_model,
                              options.robot,
                              options.validation_side_m,
                              options.speed_mps,
                              options.dt_s,
                              &out.uncalibrated,
                              error)) {
    return false;
  }
  for (double side_m : options.sides_m) {
    SideResult side;
    side.side_m = side_m;
    side.endpoint_std_m = options.noise.EndpointStdM(side_m);
    if (!ComputeCramerRaoBound(options.robot,
                               options.errors,
                               options.diameter_model,
                               side_m,
                               options.runs_per_direction,
                               options.speed_mps,
                               options.dt_s,
                               side.endpoint_std_m,
                               &side.crlb,
                               error)) {
      return false;
    }
    out.sides.push_back(side);
  }
  std::vector<std::vector<MethodStats>> stats =
      internal::RunMonteCarlo(options, out.methods, methods, progress);
  for (size_t s = 0; s < out.sides.size(); ++s) {
    out.sides[s].methods = std::move(stats[s]);
  }
  out.recommended = RecommendSides(out.methods, out.sides, out.trials);
  *result = std::move(out);
  return true;
}

}  // namespace odocal
