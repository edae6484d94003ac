// Work shared between residual blocks: every log (a run's counts, shared by
// the runs with identical counts, or a trajectory segment) is integrated once
// per parameter point, in PrepareForEvaluation, with its analytic Jacobian,
// and every SharedSegmentPoseCostFunction of that log reads the result
// (ceres::EvaluationCallback, Ceres 2.1).
//
// Units & frames: as SegmentPoseResidual (metres, radians, frame b0).
//
// The analytic Jacobian (IntegrateWithJacobian) carries d(x, y, theta) / d
// (E_b, E_d) forward through the steps of the one kinematics template
// (MakeArcIncrement / MidHeadingOf / AdvanceArcState,
// diff_drive_kinematics.h), in doubles. Per
// step, with k_L, k_R the wheel scales, b the wheelbase, l, r the counts,
// h = dtheta / 2, c the chord, phi = theta + h the mid heading:
//   d ds     / dE_b = 0,     d ds / dE_d = (k_R' r + k_L' l) / 2
//   d h      / dE_b = -h / E_b,   d h / dE_d = (k_R' r - k_L' l) / (2 b)
//   k_L' = d k_L / dE_d = -k_L / (E_d + 1),  k_R' = k_R / (E_d (E_d + 1))
//   d c      = d ds sinc(h) + ds sinc'(h) d h
//   d x     += d c cos(phi) - c sin(phi) (d theta + d h)
//   d y     += d c sin(phi) + c cos(phi) (d theta + d h)
//   d theta += 2 d h
// E_s scales the wheel arcs as E_b scales the wheelbase, so the pose is
// homogeneous in (E_s, E_b) (positions of degree 1, heading of degree 0) and
// Euler's identity gives the third column without carrying it:
//   d x / dE_s = (x - E_b d x / dE_b) / E_s,  d theta / dE_s = -E_b d theta
//   / dE_b / E_s.
#ifndef ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
#define ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "ceres/evaluation_callback.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/types.h"

namespace odocal::internal {

using IncrementsPtr = std::shared_ptr<const std::vector<CountIncrement>>;

// Logs with their distinct count increments (over all of them) and, per
// sample, which one it is. The quantities of a step that depend on the
// increment alone (its sin/cos pair, sinc, and their derivatives:
// ArcIncrement) are then made once per distinct increment and pass: the 10
// jittered 864-sample runs of the benchmark square share ~100 distinct
// increments; logs with none repeated have one per sample.
struct IndexedLogs {
  std::vector<CountIncrement> distinct;
  // Every log's samples, one log after the other: increments[i] of log j is
  // distinct[of_sample[begin[j] + i]], begin[j + 1] - begin[j] samples.
  std::vector<uint32_t> of_sample;
  std::vector<size_t> begin;  // num_logs() + 1 entries.
  size_t num_logs() const { return begin.size() - 1; }
};

IndexedLogs IndexLogs(const std::vector<IncrementsPtr>& logs);

// IntegrateIncrements(increments, WheelScalesFromErrors(nominal, errors))
// of every log from the origin, the value in .a (equal to the double pass to
// the last bit: the same template steps) and d/d[E_b, E_d, E_s] in .v
// (analytic). errors: [E_b, E_d, E_s] (types.h layout), all > 0.
void IntegrateWithJacobian(const IndexedLogs& logs,
                           const RobotParams& nominal,
                           const double* errors,
                           std::vector<Pose2T<SegmentPrediction::Jet>>* poses);
// The same for one log not yet indexed (indexes it first).
Pose2T<SegmentPrediction::Jet> IntegrateWithJacobian(
    const std::vector<CountIncrement>& increments,
    const RobotParams& nominal,
    const double* errors);

// A log compressed for the grid screen: runs of samples in which both
// wheels travel the same way (forward or backward) merged into one arc each,
// and the parameter-free factor of the bound on the end-position error that
// the merging makes (segment_predictions.cc derives it):
//   |p_compressed - p_exact| <= ScreenBoundScale(nominal, E) * bound_counts2.
// The heading is exact (linear in the counts). Turns against each other
// (one wheel forward, one backward) are kept sample by sample.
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
  // ([E_b, E_d, E_s] each), and the bound on each end position's error
  // (metres), into poses and bounds_m [point][log] (flat, num logs per
  // point). The screen logs are made at the first call.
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
  std::vector<ScreenLog> screen_logs_;  // Empty until IntegrateScreenLogs.
  IndexedLogs indexed_screen_logs_;     // Of screen_logs_' arcs.
  bool has_value_ = false;
  double last_errors_[kNumErrorParams];  // The point of predictions_.
  int num_passes_ = 0;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SEGMENT_PREDICTIONS_H_
