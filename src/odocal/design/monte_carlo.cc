#include "odocal/design/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "odocal/dataset.h"
#include "odocal/refinement.h"
#include "odocal/simulation.h"
#include "odocal/util/fail.h"
#include "odocal/util/ordered_parallel.h"

namespace odocal::internal {
namespace {

// Finished trials that may wait, per worker, for an earlier slower one.
constexpr size_t kWindowPerJob = 4;

// SplitMix64's finaliser: a bijective 64-bit mixer.
uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The simulation of one (side, trial) pair (CONVENTIONS §7).
SimulationOptions TrialSimulation(const DesignOptions& options,
                                  double side_m,
                                  int trial) {
  SimulationOptions sim;
  sim.nominal = options.robot;
  sim.errors = options.errors;
  sim.diameter_model = options.diameter_model;
  sim.side_m = side_m;
  sim.runs_per_direction = options.runs_per_direction;
  sim.speed_mps = options.speed_mps;
  sim.dt_s = options.dt_s;
  sim.slip_std = options.slip_std;
  sim.endpoint_std_m = options.noise.EndpointStdM(side_m);
  sim.yaw_std_rad = -1.0;  // The final yaw is not measured.
  sim.seed = TrialSeed(options.seed, side_m, trial);
  return sim;
}

// One method on the inputs of one trial, then its validation square.
MethodOutcome RunMethod(const DesignOptions& options,
                        Method method,
                        const MethodInputs& inputs) {
  MethodOutcome out;
  if (!inputs.return_errors) {
    out.error = inputs.no_return_errors_reason;
    return out;
  }
  // What `odocal calibrate --methods=NAME` does with the default refinement
  // options (kGlobal: the given start plus a coarse grid over the parameter
  // box, which matters on large squares where the closed forms start far
  // from the truth).
  const MethodEstimate estimate = Estimate(method, inputs, RefinementOptions());
  if (!estimate.usable) {
    out.error = estimate.method + ": " + estimate.reason;
    return out;
  }
  std::string error;
  if (!ComputeValidationError(options.robot,
                              options.errors,
                              options.diameter_model,
                              estimate.corrected,
                              options.validation_side_m,
                              options.speed_mps,
                              options.dt_s,
                              &out.validation,
                              &error)) {
    out.error = estimate.method + ": " + error;
    return out;
  }
  out.ok = true;
  out.e_b = estimate.e_b;
  out.e_d = estimate.e_d;
  return out;
}

}  // namespace

uint64_t TrialSeed(uint64_t seed, double side_m, int trial) {
  uint64_t side_bits = 0;
  std::memcpy(&side_bits, &side_m, sizeof(side_bits));
  return Mix64(Mix64(Mix64(seed) ^ side_bits) ^ static_cast<uint64_t>(trial));
}

SideSimulation SimulateSide(const DesignOptions& options, double side_m) {
  SideSimulation side;
  side.side_m = side_m;
  if (options.slip_std > 0.0) return side;  // Every trial slips its own way.
  SimulationOptions sim = TrialSimulation(options, side_m, 0);
  sim.endpoint_std_m = 0.0;
  sim.yaw_std_rad = -1.0;
  side.shared = SimulateUmbmark(sim, &side.noise_free, &side.error);
  return side;
}

bool SimulateTrial(const DesignOptions& options,
                   const SideSimulation& side,
                   int trial,
                   Dataset* dataset,
                   std::string* error) {
  const SimulationOptions sim = TrialSimulation(options, side.side_m, trial);
  if (!side.shared) {
    if (!side.error.empty()) return Fail(error, side.error);
    return SimulateUmbmark(sim, dataset, error);
  }
  // SimulateUmbmark without slip: the noise-free ends, then per run (CW runs
  // first, in order) the noise on x and y, and on yaw when measured, drawn
  // in this order from one generator seeded with the trial's seed.
  *dataset = side.noise_free;
  dataset->has_measurement = sim.endpoint_std_m > 0.0 || sim.yaw_std_rad > 0.0;
  dataset->measurement.position_std_m = sim.endpoint_std_m;
  dataset->measurement.yaw_std_rad = std::max(0.0, sim.yaw_std_rad);
  std::mt19937_64 rng(sim.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (DatasetRun& run : dataset->runs) {
    if (sim.endpoint_std_m > 0.0) {
      run.end.x_m += sim.endpoint_std_m * normal(rng);
      run.end.y_m += sim.endpoint_std_m * normal(rng);
    }
    if (sim.yaw_std_rad >= 0.0) {
      run.has_end_yaw = true;
      if (sim.yaw_std_rad > 0.0)
        run.end.yaw_rad += sim.yaw_std_rad * normal(rng);
    }
  }
  return true;
}

TrialOutcome RunTrial(const DesignOptions& options,
                      const std::vector<Method>& methods,
                      const SideSimulation& side,
                      int trial) {
  TrialOutcome outcome;
  Dataset dataset;
  std::string error;
  if (!SimulateTrial(options, side, trial, &dataset, &error)) {
    outcome.methods.resize(methods.size());
    for (MethodOutcome& out : outcome.methods) out.error = error;
    return outcome;
  }
  const MethodInputs inputs = PrepareMethodInputs(dataset);
  for (Method method : methods) {
    outcome.methods.push_back(RunMethod(options, method, inputs));
  }
  return outcome;
}

TrialOutcome RunTrial(const DesignOptions& options,
                      const std::vector<Method>& methods,
                      double side_m,
                      int trial) {
  return RunTrial(options, methods, SimulateSide(options, side_m), trial);
}

void MethodStatsAccumulator::Add(const MethodOutcome& outcome) {
  if (!outcome.ok) {
    if (failures_ == 0) first_failure_ = outcome.error;
    ++failures_;
    return;
  }
  const double e_b_error = outcome.e_b - truth_.e_b;
  const double e_d_error = outcome.e_d - truth_.e_d;
  sum_e_b_error_ += e_b_error;
  sum_e_d_error_ += e_d_error;
  sum_e_b_error2_ += e_b_error * e_b_error;
  sum_e_d_error2_ += e_d_error * e_d_error;
  sum_validation_cw_m_ += outcome.validation.cw_m;
  sum_validation_ccw_m_ += outcome.validation.ccw_m;
  sum_validation_mean_m_ += outcome.validation.MeanM();
  ++successes_;
}

MethodStats MethodStatsAccumulator::Stats(const std::string& method) const {
  MethodStats stats;
  stats.method = method;
  stats.failures = failures_;
  stats.first_failure = first_failure_;
  if (successes_ == 0) return stats;
  const double n = successes_;
  stats.e_b_bias = sum_e_b_error_ / n;
  stats.e_d_bias = sum_e_d_error_ / n;
  stats.e_b_rmse = std::sqrt(sum_e_b_error2_ / n);
  stats.e_d_rmse = std::sqrt(sum_e_d_error2_ / n);
  stats.validation_error_m = sum_validation_mean_m_ / n;
  stats.validation_error_cw_m = sum_validation_cw_m_ / n;
  stats.validation_error_ccw_m = sum_validation_ccw_m_ / n;
  return stats;
}

std::vector<std::vector<MethodStats>> RunMonteCarlo(
    const DesignOptions& options,
    const std::vector<std::string>& names,
    const std::vector<Method>& methods,
    const DesignProgress& progress) {
  const size_t trials = size_t(options.trials);
  const size_t total = options.sides_m.size() * trials;
  std::vector<std::vector<MethodStats>> stats(options.sides_m.size());
  std::vector<MethodStatsAccumulator> side_sums;  // Of the current side.
  // Pair i is trial i % trials of side i / trials: consumed in this order,
  // every side's sums are added in trial order.
  // The per-side invariants, once per side (not per trial).
  std::vector<SideSimulation> sides;
  for (double side_m : options.sides_m) {
    sides.push_back(SimulateSide(options, side_m));
  }
  const auto compute = [&](size_t i) {
    return RunTrial(options, methods, sides[i / trials], int(i % trials));
  };
  const auto consume = [&](size_t i, const TrialOutcome& outcome) {
    if (i % trials == 0) {
      side_sums.assign(methods.size(), MethodStatsAccumulator(options.errors));
    }
    for (size_t m = 0; m < methods.size(); ++m) {
      side_sums[m].Add(outcome.methods[m]);
    }
    if (i % trials == trials - 1) {
      for (size_t m = 0; m < methods.size(); ++m) {
        stats[i / trials].push_back(side_sums[m].Stats(names[m]));
      }
    }
    if (progress) progress(int(i + 1), int(total));
  };
  RunOrdered<TrialOutcome>(total,
                           options.jobs,
                           kWindowPerJob * size_t(options.jobs),
                           compute,
                           consume);
  return stats;
}

}  // namespace odocal::internal
