// SummariseDataset: what `odocal info` reports of a dataset.
#include <cmath>

#include "odocal/dataset.h"
#include "odocal/odometry.h"

namespace odocal {
namespace {

// The intervals of a relative-motions run: duration the sum of dt_s, the
// nominal robot's travel and turn from the wheel rotations (radius D / 2
// per radian, CONVENTIONS §2), the sensor's from its motions.
RunSummary SummariseMotions(const Dataset& dataset, const DatasetRun& run) {
  RunSummary summary;
  summary.samples = run.motions.size();
  const double left_radius_m = 0.5 * dataset.robot.wheel_diameter_left_m;
  const double right_radius_m = 0.5 * dataset.robot.wheel_diameter_right_m;
  for (const RelativeMotion& motion : run.motions) {
    const double left_m = left_radius_m * motion.left_rad;
    const double right_m = right_radius_m * motion.right_rad;
    summary.duration_s += motion.dt_s;
    summary.distance_m += std::fabs(0.5 * (left_m + right_m));
    summary.turn_rad +=
        std::fabs((right_m - left_m) / dataset.robot.wheelbase_m);
    summary.sensor_distance_m +=
        std::hypot(motion.sensor_motion.x_m, motion.sensor_motion.y_m);
    summary.sensor_turn_rad += std::fabs(motion.sensor_motion.yaw_rad);
  }
  return summary;
}

RunSummary Summarise(const Dataset& dataset, const DatasetRun& run) {
  if (dataset.type == ExperimentType::kRelativeMotions) {
    return SummariseMotions(dataset, run);
  }
  RunSummary summary;
  summary.samples = run.encoders.size();
  if (!run.encoders.empty()) {
    summary.duration_s = run.encoders.back().t_s - run.encoders.front().t_s;
  }
  summary.distance_m = OdometryPathLengthM(dataset.robot, run.encoders);
  return summary;
}

}  // namespace

DatasetSummary SummariseDataset(const Dataset& dataset) {
  DatasetSummary summary;
  summary.runs.reserve(dataset.runs.size());
  for (const DatasetRun& run : dataset.runs) {
    summary.num_cw += run.direction == Direction::kCw ? 1 : 0;
    summary.num_ccw += run.direction == Direction::kCcw ? 1 : 0;
    summary.runs.push_back(Summarise(dataset, run));
  }
  return summary;
}

}  // namespace odocal
