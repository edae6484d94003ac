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
                    const RobotParams& nominal,
                    const RobotParams* corrected) {
  RunPlot plot;
  plot.id = run.id;
  const std::vector<Pose2> nominal_poses =
      OdometryTrajectory(nominal, run.encoders);
  plot.nominal = Downsample(nominal_poses);
  std::vector<Pose2> corrected_poses;
  if (corrected != nullptr) {
    corrected_poses = OdometryTrajectory(*corrected, run.encoders);
    plot.corrected = Downsample(corrected_poses);
  }
  std::vector<Pose2> truth_poses;
  for (const TrajectorySample& sample : run.ground_truth) {
    truth_poses.push_back(sample.T_o_b);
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

RunGroups GroupRuns(const Dataset& dataset, const RobotParams* corrected) {
  RunGroups groups;
  for (const DatasetRun& run : dataset.runs) {
    if (run.encoders.empty()) continue;
    RunPlot plot = MakeRunPlot(run, dataset.robot, corrected);
    switch (run.direction) {
      case Direction::kCw:
        groups.cw.runs.push_back(std::move(plot));
        break;
      case Direction::kCcw:
        groups.ccw.runs.push_back(std::move(plot));
        break;
      case Direction::kNone:
        groups.trajectories.runs.push_back(std::move(plot));
        break;
    }
  }
  return groups;
}

}  // namespace odocal::internal
