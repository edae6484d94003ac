// The Ceres problem of the refinement: one SharedSegmentPoseCostFunction per
// term over the parameter block [E_b, E_d, E_s], a SegmentPredictions
// evaluation callback that integrates each log once per point, the robust
// loss, the box bounds; and every evaluation the refinement needs (cost,
// raw residuals, Jacobian), through ceres::Problem::Evaluate.
//
// Units & frames: residuals as SegmentPoseResidual (whitened: unitless; raw:
// metres and radians). E_b, E_d, E_s are dimensionless ratios.
#ifndef ODOCAL_REFINE_PROBLEM_H_
#define ODOCAL_REFINE_PROBLEM_H_

#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "ceres/ceres.h"
#include "odocal/dataset.h"
#include "odocal/refine/passes/screen.h"
#include "odocal/refine/residuals/marker_offset_residual.h"
#include "odocal/refine/segment_predictions.h"
#include "odocal/refine/terms.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// The robust loss, already in whitened units: loss scale / position std.
struct LossSpec {
  LossType type = LossType::kNone;
  double end_scale = 1.0;
  double segment_scale = 1.0;
};

// What one solve estimates besides E_b and E_d, decided by the cascade
// (refinement.cc): estimate_sensor_mount by the mount rule (SolveAligned),
// estimate_scale by the E_s rule (SolveWithScaleRule).
struct SolveMode {
  bool estimate_scale = false;  // E_s free in the box, else held.
  // The segments are compared through the marker offset block T_b_m
  // (residuals/marker_offset_residual.h), bounded by mount_box; never with
  // end terms alone.
  bool estimate_sensor_mount = false;
  SensorMountBox mount_box;  // RefinementOptions::mount_box.
};

// Estimated error parameters (E_b, E_d[, E_s]): 2 or 3.
int NumErrorParameters(const SolveMode& mode);
// All estimated parameters: the error parameters and, with
// estimate_sensor_mount, the 3 of the marker offset.
int NumEstimatedParameters(const SolveMode& mode);

class RefinementProblem {
 public:
  // 'params' is the parameter block the solves move (not owned; it must
  // outlive this object). E_s is held constant unless mode.estimate_scale.
  // With mode.estimate_sensor_mount every segment term also takes the
  // marker offset block marker_offset() (MarkerOffsetSegmentCostFunction),
  // bounded by mode.mount_box.
  RefinementProblem(const Terms& terms,
                    const SolveMode& mode,
                    const Weights& weights,
                    const LossSpec& loss,
                    const RobotParams& nominal,
                    const ParameterBox& box,
                    double* params);

  ceres::Problem* problem() { return problem_.get(); }
  double* params() { return params_; }
  // The marker offset block T_b_m (residuals/marker_offset_residual.h
  // layout), owned here; in the problem only with
  // SolveMode::estimate_sensor_mount and segments, else it stays 0.
  double* marker_offset() { return marker_offset_; }
  bool has_marker_offset() const { return has_marker_offset_; }

  // Evaluations at the current value of params(); false when Ceres cannot
  // evaluate there (a non-finite residual or Jacobian).
  // The cost with the loss: 0.5 sum rho(|r_block|^2).
  bool EvaluateCost(double* cost);
  // Residuals without loss and whitening (predicted - measured, metres and
  // radians), rows in the order of RowGroups.
  bool EvaluateRawResiduals(std::vector<double>* raw);
  // The Jacobian of the whitened residuals (loss applied) in the tangent
  // space: one row per residual, one column per estimated parameter.
  bool EvaluateJacobian(Eigen::MatrixXd* jacobian);

  // The grid screen's costs at 'at' (not params()), without Ceres and
  // without derivatives. ScreenCost: the cost of EvaluateCost, every log
  // integrated once in double (false when it is not finite).
  // ScreenCostsWithBound: at each of 'points', on the compressed logs
  // (ScreenLog, ~10x fewer steps on jittered logs), with bounds[p] >=
  // |costs[p] - ScreenCost(points[p])| (infinite where a yaw residual is
  // within 1e-6 rad of its +-pi wrap); costs[p] is NaN where it is not
  // finite.
  bool ScreenCost(const double* at, double* cost);
  void ScreenCostsWithBound(const std::vector<const double*>& points,
                            std::vector<double>* costs,
                            std::vector<double>* bounds);

  // Passes over every log with the Jacobian so far (one per point Ceres
  // evaluated, SegmentPredictions::num_passes).
  int num_passes() const { return predictions_->num_passes(); }

 private:
  // A residual block of problem_ as ScreenCost evaluates it.
  struct ScreenBlock {
    int log = 0;
    SegmentPoseMeasurement measurement;
    const ceres::LossFunction* loss = nullptr;  // Owned by problem_.
  };

  std::unique_ptr<SegmentPredictions> predictions_;  // Outlives problem_.
  std::vector<ScreenBlock> screen_blocks_;
  ScreenLogs screen_logs_;  // Of the logs of predictions_.
  // The cost of the blocks over 'poses' (one per log); with 'bounds_m'
  // (each log's end position error bound) also the bound on its error in
  // *bound.
  double ScreenCostOf(const Pose2T<double>* poses,
                      const double* bounds_m,
                      double* bound) const;

  std::vector<Pose2T<double>> screen_poses_;  // Scratch of the screen.
  std::vector<double> screen_bounds_m_;
  std::unique_ptr<ceres::Problem> problem_;
  // The same residual blocks, unwhitened (unit stds) and without loss: its
  // residuals are the raw predicted - measured errors, exactly.
  std::unique_ptr<ceres::Problem> raw_problem_;
  double* const params_;
  double marker_offset_[kNumMarkerOffsetParams] = {0.0, 0.0, 0.0};
  bool has_marker_offset_ = false;
};

// The robust loss of 'options' at the current weights: the automatic scale
// is a multiple of the known position std, or else of 1.4826 x the median
// absolute position residual at 'start'. False and 'reason' when the
// residuals cannot be evaluated at 'start'.
bool ResolveLoss(const RefinementOptions& options,
                 const Dataset& dataset,
                 const Terms& terms,
                 const SolveMode& mode,
                 const Weights& weights,
                 const double* start,
                 LossSpec* loss,
                 std::string* reason);

ceres::Solver::Options SolverOptions(const RefinementOptions& options);

// What the steps of RefineCalibration share: the inputs, the current
// weights and loss, and the problem built from them.
struct RefinementState {
  RefinementState(const Dataset& dataset,
                  const RefinementOptions& options,
                  const Terms& terms,
                  const SolveMode& mode,
                  const ErrorParams& start);

  // Resolves the loss at the current weights and rebuilds the problem; false
  // and 'reason' when the loss cannot be resolved.
  bool Rebuild(std::string* reason);

  const Dataset& dataset;
  const RefinementOptions& options;
  const Terms& terms;
  const SolveMode mode;
  const ceres::Solver::Options solver;
  double given[kNumErrorParams];   // The start, clamped into the box.
  double params[kNumErrorParams];  // The block the problem moves.
  Weights weights;
  LossSpec loss;
  std::unique_ptr<RefinementProblem> problem;
  // Passes with the Jacobian of the problems Rebuild replaced.
  int replaced_passes = 0;
  int num_builds = 0;  // Problems Rebuild made.

  // Passes over every log with the Jacobian so far, every problem built.
  int NumPasses() const;
};

// One converged (or not) solve.
struct Minimum {
  double params[kNumErrorParams] = {1.0, 1.0, 1.0};
  double marker_offset[kNumMarkerOffsetParams] = {0.0, 0.0, 0.0};
  double cost = 0.0;
  double initial_cost = 0.0;  // At the start (Ceres' initial_cost).
  int iterations = 0;
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;
};

// Solves from 'start' (and a zero marker offset); leaves problem->params()
// and problem->marker_offset() at the answer.
Minimum SolveFrom(const double* start,
                  const ceres::Solver::Options& solver,
                  int verbosity,
                  RefinementProblem* problem);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PROBLEM_H_
