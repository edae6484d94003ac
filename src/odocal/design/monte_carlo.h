// The Monte Carlo of the track-design study (DesignTrack in
// odocal/track_design.h): the trials of every (side, trial) pair, run on the
// one worker pool (util/ordered_parallel.h) and reduced in trial order, so
// that the statistics do not depend on the number of jobs.
//
// Units & frames: as odocal/track_design.h (m, rad; E_b, E_d dimensionless).
#ifndef ODOCAL_DESIGN_MONTE_CARLO_H_
#define ODOCAL_DESIGN_MONTE_CARLO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/methods.h"
#include "odocal/track_design.h"

namespace odocal::internal {

// The seed of one (side, trial) pair: depends on the user seed, the side's
// value (not its position in the list) and the trial index only.
uint64_t TrialSeed(uint64_t seed, double side_m, int trial);

// What one method gave in one trial.
struct MethodOutcome {
  bool ok = false;
  double e_b = 0.0;
  double e_d = 0.0;
  ValidationError validation;  // Of the corrected robot; set when ok.
  std::string error;           // Why not ok.
};

struct TrialOutcome {
  std::vector<MethodOutcome> methods;  // In the study's method order.
};

// Simulates the UMBmark dataset of trial 'trial' on side 'side_m'
// (CONVENTIONS §7) and estimates (E_b, E_d) with every method in 'methods',
// as `odocal calibrate` does with the default refinement options. 'options'
// must be valid (DesignOptions::IsValid). Safe to call from several threads.
TrialOutcome RunTrial(const DesignOptions& options,
                      const std::vector<Method>& methods,
                      double side_m,
                      int trial);

// What every trial on one side shares, computed once per side: without slip
// (options.slip_std == 0) the trials' datasets differ only in the noise on
// the measured ends, so the side holds the noise-free simulation (commanded
// counts and true ends of every run); with slip it holds nothing.
struct SideSimulation {
  double side_m = 0.0;
  bool shared = false;  // 'noise_free' holds the side's simulation.
  Dataset noise_free;
  std::string error;  // Set when the side cannot be simulated.
};
SideSimulation SimulateSide(const DesignOptions& options, double side_m);

// The dataset of trial 'trial' on 'side': the same, bit for bit, as
// SimulateUmbmark with that trial's options (seed TrialSeed), from the
// shared simulation when there is one.
bool SimulateTrial(const DesignOptions& options,
                   const SideSimulation& side,
                   int trial,
                   Dataset* dataset,
                   std::string* error);

// RunTrial on a side simulated once (SimulateSide).
TrialOutcome RunTrial(const DesignOptions& options,
                      const std::vector<Method>& methods,
                      const SideSimulation& side,
                      int trial);

// The statistics of one method on one side, from its outcomes added in trial
// order (MethodStats of odocal/track_design.h).
class MethodStatsAccumulator {
 public:
  explicit MethodStatsAccumulator(const ErrorParams& truth) : truth_(truth) {}

  void Add(const MethodOutcome& outcome);
  MethodStats Stats(const std::string& method) const;

 private:
  ErrorParams truth_;
  int successes_ = 0;
  int failures_ = 0;
  std::string first_failure_;
  double sum_e_b_error_ = 0.0;  // Of (estimate - truth).
  double sum_e_d_error_ = 0.0;
  double sum_e_b_error2_ = 0.0;  // Of (estimate - truth)^2.
  double sum_e_d_error2_ = 0.0;
  double sum_validation_cw_m_ = 0.0;
  double sum_validation_ccw_m_ = 0.0;
  double sum_validation_mean_m_ = 0.0;
};

// Runs every (side, trial) pair of 'options' on options.jobs threads and
// reduces them in trial order: per side (options.sides_m order) one
// MethodStats per method ('names' order, 'methods' their parsed values).
// 'progress' (may be null) is called on the calling thread after each pair.
std::vector<std::vector<MethodStats>> RunMonteCarlo(
    const DesignOptions& options,
    const std::vector<std::string>& names,
    const std::vector<Method>& methods,
    const DesignProgress& progress);

}  // namespace odocal::internal

#endif  // ODOCAL_DESIGN_MONTE_CARLO_H_
