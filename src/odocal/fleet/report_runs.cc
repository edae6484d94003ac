#include "odocal/fleet/report_runs.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "odocal/odometry.h"

namespace odocal::internal {
namespace {

bool Finite(const Pose2& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m);
}

// p - q.
Point Difference(const Point& p, const Pose2& q) {
  return {p.x_m - q.x_m, p.y_m - q.y_m};
}

RunGroup* GroupOf(Direction direction, RunGroups* groups) {
  switch (direction) {
    case Direction::kCw:
      return &groups->cw;
    case Direction::kCcw:
      return &groups->ccw;
    case Direction::kNone:
      break;
  }
  return &groups->trajectories;
}

// The CW and CCW scatter: the result's per-run return errors before and,
// with 'chosen', after correction, and the centres its measures hold.
void AddSquareErrors(const CalibrationResult& result,
                     const MethodEstimate* chosen,
                     RunGroups* groups) {
  if (!result.return_errors) return;
  const std::vector<RunReturnError>& before = result.return_errors->runs;
  const ReturnErrors* after =
      chosen != nullptr ? result.ReturnErrorsAfter(chosen->method) : nullptr;
  for (size_t i = 0; i < before.size(); ++i) {
    if (before[i].direction == Direction::kNone) continue;
    ErrorPoint point;
    point.id = before[i].id;
    point.before = {before[i].x_m, before[i].y_m};
    // Same runs in the same order (ComputeReturnErrors on one dataset).
    if (after != nullptr && i < after->runs.size() &&
        after->runs[i].id == before[i].id) {
      point.has_after = true;
      point.after = {after->runs[i].x_m, after->runs[i].y_m};
    }
    GroupOf(before[i].direction, groups)->errors.push_back(point);
  }
  const auto set = [](const CentreOfGravity& centre, Point* point) {
    *point = {centre.x_m, centre.y_m};
    return true;
  };
  if (result.before) {
    groups->cw.centres.has_before =
        set(result.before->cw, &groups->cw.centres.before);
    groups->ccw.centres.has_before =
        set(result.before->ccw, &groups->ccw.centres.before);
  }
  if (chosen != nullptr && chosen->after) {
    groups->cw.centres.has_after =
        set(chosen->after->cw, &groups->cw.centres.after);
    groups->ccw.centres.has_after =
        set(chosen->after->ccw, &groups->ccw.centres.after);
  }
}

// The trajectory scatter, which no table measures: each run's end minus
// its odometry's end, and their means.
void AddTrajectoryErrors(bool has_corrected, RunGroup* group) {
  Point sum_before, sum_after;
  for (const RunPlot& run : group->runs) {
    if (!run.has_errors) continue;
    group->errors.push_back(
        {run.id, run.error_before, has_corrected, run.error_after});
    sum_before = {sum_before.x_m + run.error_before.x_m,
                  sum_before.y_m + run.error_before.y_m};
    sum_after = {sum_after.x_m + run.error_after.x_m,
                 sum_after.y_m + run.error_after.y_m};
  }
  if (group->errors.empty()) return;
  const double n = static_cast<double>(group->errors.size());
  group->centres = {true,
                    {sum_before.x_m / n, sum_before.y_m / n},
                    has_corrected,
                    {sum_after.x_m / n, sum_after.y_m / n}};
}

}  // namespace

std::vector<Point> Downsample(const std::vector<Pose2>& poses) {
  std::vector<Point> points;
  if (poses.empty()) return points;
  const size_t stride = std::max<size_t>(
      1, (poses.size() + kMaxPolylinePoints - 1) / kMaxPolylinePoints);
  for (size_t i = 0; i < poses.size(); i += stride) {
    if (Finite(poses[i])) points.push_back({poses[i].x_m, poses[i].y_m});
  }
  if ((poses.size() - 1) % stride != 0 && Finite(poses.back())) {
    points.push_back({poses.back().x_m, poses.back().y_m});
  }
  return points;
}

RunPlot MakeRunPlot(const DatasetRun& run,
                    const std::vector<EncoderSample>& counts,
                    const RobotParams& nominal,
                    const RobotParams* corrected) {
  RunPlot plot;
  plot.id = run.id;
  const std::vector<Pose2> nominal_poses = OdometryTrajectory(nominal, counts);
  plot.nominal = Downsample(nominal_poses);
  std::vector<Pose2> corrected_poses;
  if (corrected != nullptr) {
    corrected_poses = OdometryTrajectory(*corrected, counts);
    plot.corrected = Downsample(corrected_poses);
  }
  std::vector<Pose2> truth_poses;
  for (const TrajectorySample& sample : run.ground_truth) {
    truth_poses.push_back(sample.T_w_b);
  }
  plot.truth = Downsample(truth_poses);
  if (run.has_end && Finite(run.end)) {
    plot.has_end = true;
    plot.end = {run.end.x_m, run.end.y_m};
  } else if (!truth_poses.empty() && Finite(truth_poses.back())) {
    plot.has_end = true;
    plot.end = {truth_poses.back().x_m, truth_poses.back().y_m};
  }
  if (plot.has_end && !nominal_poses.empty() && Finite(nominal_poses.back())) {
    plot.has_errors = true;
    plot.error_before = Difference(plot.end, nominal_poses.back());
    plot.error_after = plot.error_before;
    if (!corrected_poses.empty() && Finite(corrected_poses.back())) {
      plot.error_after = Difference(plot.end, corrected_poses.back());
    } else {
      plot.has_errors = corrected == nullptr;
    }
  }
  return plot;
}

RunGroups GroupRuns(const Dataset& dataset,
                    const CalibrationResult& result,
                    const std::string& method) {
  const MethodEstimate* chosen = method.empty() ? nullptr : result.Find(method);
  if (chosen != nullptr && !chosen->usable) chosen = nullptr;
  const RobotParams* corrected =
      chosen != nullptr ? &chosen->corrected : nullptr;
  RunGroups groups;
  for (const DatasetRun& run : dataset.runs) {
    // A square run without a log drove the commanded square (io's rule, as
    // in ComputeReturnErrors).
    std::vector<EncoderSample> storage;
    const std::vector<EncoderSample>* counts =
        RunCounts(dataset, run, &storage, nullptr);
    if (counts == nullptr || counts->empty()) continue;
    GroupOf(run.direction, &groups)
        ->runs.push_back(MakeRunPlot(run, *counts, dataset.robot, corrected));
  }
  AddSquareErrors(result, chosen, &groups);
  AddTrajectoryErrors(corrected != nullptr, &groups.trajectories);
  return groups;
}

}  // namespace odocal::internal
