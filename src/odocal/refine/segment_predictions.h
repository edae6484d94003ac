// Work shared between residual blocks: every log (a run's counts, shared by
// the runs with identical counts, or a trajectory segment) is integrated once
// per parameter point, in PrepareForEvaluation, and every
// SharedSegmentPoseCostFunction of that log reads the result
// (ceres::EvaluationCallback, Ceres 2.1).
//
// Units & frames: as SegmentPoseResidual (metres, radians, frame b0).
#ifndef ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
#define ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_

#include <memory>
#include <vector>

#include "ceres/evaluation_callback.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/types.h"

namespace odocal::internal {

using IncrementsPtr = std::shared_ptr<const std::vector<CountIncrement>>;

class SegmentPredictions : public ceres::EvaluationCallback {
 public:
  // 'errors' is the problem's parameter block [E_b, E_d, E_s]: Ceres writes
  // the point to evaluate into it before it calls PrepareForEvaluation. Not
  // owned; it must outlive this object.
  SegmentPredictions(std::vector<IncrementsPtr> logs,
                     const RobotParams& nominal,
                     const double* errors);

  // Integrates every log at the current point: with the Jacobian (Jets) when
  // evaluate_jacobians, else in double. A point already integrated (with the
  // Jacobian when asked for) is not integrated again.
  void PrepareForEvaluation(bool evaluate_jacobians,
                            bool new_evaluation_point) override;

  // The prediction of log 'log'; stable for the lifetime of this object.
  const SegmentPrediction* prediction(int log) const;

 private:
  const std::vector<IncrementsPtr> logs_;
  const RobotParams nominal_;
  const double* const errors_;
  std::vector<SegmentPrediction> predictions_;
  bool has_value_ = false;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
