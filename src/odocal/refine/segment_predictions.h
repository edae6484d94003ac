// Work shared between residual blocks: every log (a run's counts, shared by
// the runs with identical counts, or a trajectory segment) is integrated once
// per parameter point, in PrepareForEvaluation, with its analytic Jacobian,
// and every SharedSegmentPoseCostFunction of that log reads the result
// (ceres::EvaluationCallback, Ceres 2.1).
//
// Units & frames: as SegmentPoseResidual (metres, radians, frame b0).
//
// The passes themselves (one table per distinct increment, two or four logs
// per register): passes/indexed_passes.h; the grid screen's: passes/screen.h.
#ifndef ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
#define ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_

#include <memory>
#include <vector>

#include "ceres/evaluation_callback.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/passes/indexed_passes.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/types.h"

namespace odocal::internal {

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
  const std::vector<IncrementsPtr>& logs() const { return logs_; }

  // The prediction of log 'log'; stable for the lifetime of this object.
  const SegmentPrediction* prediction(int log) const;

  // The cheap pass: every log integrated at 'errors' in double, values only
  // (no derivatives, no Ceres; the global start's grid screen), through the
  // indexed logs: equal to IntegrateIncrements to the bit. Does not touch
  // the predictions.
  void IntegrateValues(const double* errors,
                       std::vector<Pose2T<double>>* poses) const;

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
  bool has_value_ = false;
  double last_errors_[kNumErrorParams];  // The point of predictions_.
  int num_passes_ = 0;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
