// Work shared between residual blocks: every log (a run's counts, shared by
// the runs with identical counts, or a trajectory segment) is integrated once
// per parameter point, in PrepareForEvaluation, with its analytic Jacobian,
// and every SharedSegmentPoseCostFunction of that log reads the result
// (ceres::EvaluationCallback, Ceres 2.1).
//
// Units & frames: as SegmentPoseResidual (metres, radians, frame b0).
//
// The passes themselves (one table per distinct increment, two logs or
// grid points per register): indexed_passes.h.
#ifndef ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
#define ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_

#include <memory>
#include <vector>

#include "ceres/evaluation_callback.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/indexed_passes.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/types.h"

namespace odocal::internal {

// A log compressed for the grid screen: runs of samples in which both
// wheels travel the same way (forward or backward), and runs in which they
// turn against each other the same way, merged into one arc each, and the
// parameter-free factor of the bound on the end-position error that the
// merging makes (segment_predictions.cc derives both kinds):
//   |p_compressed - p_exact| <= ScreenBoundScale(nominal, E) * bound_counts2.
// The heading is exact (linear in the counts). Samples without motion stay
// arcs of their own.
struct ScreenLog {
  std::vector<CountIncrement> arcs;
  double bound_counts2 = 0.0;
};

// Merges runs of at most kMaxScreenArcSamples samples while a run's bound
// factor stays below max_arc_bound_counts2.
ScreenLog CompressForScreen(const std::vector<CountIncrement>& increments,
                            double max_arc_bound_counts2);

// k_L k_R / b max(E_d, 1 / E_d) of the wheel scales at 'errors' (metres per
// count^2): the parameter part of the screen bound.
double ScreenBoundScale(const RobotParams& nominal, const double* errors);

class SegmentPredictions : public ceres::EvaluationCallback {
 public:
  // 'errors' is the problem's parameter block [E_b, E_d, E_s]: Ceres writes
  // the point to evaluate into it before it calls PrepareForEvaluation. Not
  // owned; it must outlive this object.
  SegmentPredictions(std::vector<IncrementsPtr> logs,
                     const RobotParams& nominal,
                     const double* errors);

  // Integrates every log at the current point, always with the Jacobian
  // (the indexed IntegrateWithJacobian costs less than a plain template
  // pass on a jittered log: Ceres asks for the Jacobian at an accepted step
  // after evaluating its cost, and then gets it without a second pass). The
  // two points last integrated (the same parameter values) are not
  // integrated again.
  void PrepareForEvaluation(bool evaluate_jacobians,
                            bool new_evaluation_point) override;

  size_t num_logs() const { return logs_.size(); }

  // The prediction of log 'log'; stable for the lifetime of this object.
  const SegmentPrediction* prediction(int log) const;

  // The cheap pass: every log integrated at 'errors' in double, values only
  // (no derivatives, no Ceres; the global start's grid screen), through the
  // indexed logs: equal to IntegrateIncrements to the bit. Does not touch
  // the predictions.
  void IntegrateValues(const double* errors,
                       std::vector<Pose2T<double>>* poses) const;

  // The cheaper pass: every log's ScreenLog integrated at each of 'points'
  // ([E_b, E_d, E_s] each) with the polynomial sin/cos
  // (Trigonometry::kPolynomial), and the bound on each end position's error
  // against the exact pass (metres: the merging's and the sin/cos's), into
  // poses and bounds_m [point][log] (flat, num logs per point). The screen
  // logs are made at the first call.
  void IntegrateScreenLogs(const std::vector<const double*>& points,
                           std::vector<Pose2T<double>>* poses,
                           std::vector<double>* bounds_m);

  // Passes over every log so far with the Jacobian (one per evaluation
  // point; IntegrateValues is not counted).
  int num_passes() const { return num_passes_; }

 private:
  const std::vector<IncrementsPtr> logs_;
  const RobotParams nominal_;
  const IndexedLogs indexed_;  // Of logs_, for the solves.
  const double* const errors_;
  std::vector<SegmentPrediction> predictions_;
  std::vector<Pose2T<SegmentPrediction::Jet>> poses_;  // At last_errors_.
  // The point integrated before that, kept: a solve that rejects its last
  // step ends at it, and the covariance is evaluated there.
  std::vector<Pose2T<SegmentPrediction::Jet>> previous_poses_;
  double previous_errors_[kNumErrorParams];
  bool has_previous_ = false;
  // The ScreenLogs, made at the first IntegrateScreenLogs: their arcs
  // indexed (begin empty until then) and, per log, the factors of the
  // bound: the merging's (ScreenLog::bound_counts2) and the polynomial
  // sin/cos's (PolynomialTrigBound).
  struct ScreenBound {
    double counts2;
    double abs_left_counts, abs_right_counts;
  };
  IndexedLogs indexed_screen_logs_;
  std::vector<ScreenBound> screen_bounds_;
  bool has_value_ = false;
  double last_errors_[kNumErrorParams];  // The point of predictions_.
  int num_passes_ = 0;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
