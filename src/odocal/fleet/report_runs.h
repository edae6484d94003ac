// What the calibration report shows of each run: its paths (odometry with
// the nominal and the corrected robot, the ground truth), its measured end
// and its return errors before and after correction, grouped by direction.
//
// Units & frames: metres in the run's frame (start pose (0, 0, 0), x
// forward, y left). eps = p_measured - p_odometry (CONVENTIONS §4).
#ifndef ODOCAL_FLEET_REPORT_RUNS_H_
#define ODOCAL_FLEET_REPORT_RUNS_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/fleet/report_plot_area.h"
#include "odocal/types.h"

namespace odocal::internal {

// Long logs are drawn with at most this many points per polyline.
constexpr int kMaxPolylinePoints = 400;

struct RunPlot {
  std::string id;
  std::vector<Point> nominal;    // Odometry with the nominal robot.
  std::vector<Point> corrected;  // Odometry with the corrected robot.
  std::vector<Point> truth;      // Ground-truth trajectory, if recorded.
  bool has_end = false;
  Point end;  // Measured end (or last ground-truth pose).
  bool has_errors = false;
  Point error_before;  // eps with the nominal robot.
  Point error_after;   // eps with the corrected robot.
};

// Every stride-th finite pose (stride: at most kMaxPolylinePoints points),
// and the last one.
std::vector<Point> Downsample(const std::vector<Pose2>& poses);

// 'corrected' may be null (no usable method): then 'corrected' stays empty
// and the errors after equal those before.
RunPlot MakeRunPlot(const DatasetRun& run,
                    const RobotParams& nominal,
                    const RobotParams* corrected);

struct RunGroup {
  Direction direction = Direction::kNone;
  std::string key;    // "cw", "ccw", "trajectories".
  std::string label;  // "CW", "CCW", "Trajectory".
  std::vector<RunPlot> runs;
};

// The runs with an encoder log by direction: CW, CCW, trajectories.
struct RunGroups {
  RunGroup cw{Direction::kCw, "cw", "CW", {}};
  RunGroup ccw{Direction::kCcw, "ccw", "CCW", {}};
  RunGroup trajectories{Direction::kNone, "trajectories", "Trajectory", {}};
  bool empty() const {
    return cw.runs.empty() && ccw.runs.empty() && trajectories.runs.empty();
  }
};
RunGroups GroupRuns(const Dataset& dataset, const RobotParams* corrected);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_RUNS_H_
