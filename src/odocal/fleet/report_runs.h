// What the calibration report shows of each run: its paths (odometry with
// the nominal and the corrected robot, the ground truth), its measured end
// and its return errors before and after correction, grouped by direction.
// The return errors of square runs and their centres are the result's own
// (CalibrationResult::return_errors, return_errors_after, before and the
// estimate's after): the numbers the tables print. Only trajectory runs,
// which no table measures, get theirs here (last ground-truth pose minus
// the odometry's end).
//
// Units & frames: metres in the run's frame (start pose (0, 0, 0), x
// forward, y left). eps = p_measured - p_odometry (CONVENTIONS §4).
#ifndef ODOCAL_FLEET_REPORT_RUNS_H_
#define ODOCAL_FLEET_REPORT_RUNS_H_

#include <string>
#include <vector>

#include "odocal/calibration.h"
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

// 'counts' are the run's cumulative counts (its log, or the commanded
// square: RunCounts). 'corrected' may be null (no usable method): then
// 'corrected' stays empty and the errors after equal those before.
RunPlot MakeRunPlot(const DatasetRun& run,
                    const std::vector<EncoderSample>& counts,
                    const RobotParams& nominal,
                    const RobotParams* corrected);

// One point of a return-error scatter.
struct ErrorPoint {
  std::string id;  // The run's id.
  Point before;    // eps with the nominal robot.
  bool has_after = false;
  Point after;  // eps with the corrected robot.
};

// The centres of gravity of a group's return errors.
struct Centres {
  bool has_before = false;
  Point before;
  bool has_after = false;
  Point after;
};

struct RunGroup {
  Direction direction = Direction::kNone;
  std::string key;    // "cw", "ccw", "trajectories".
  std::string label;  // "CW", "CCW", "Trajectory".
  std::vector<RunPlot> runs;
  std::vector<ErrorPoint> errors;
  Centres centres;
};

// The runs with counts by direction: CW, CCW, trajectories.
struct RunGroups {
  RunGroup cw{Direction::kCw, "cw", "CW", {}, {}, {}};
  RunGroup ccw{Direction::kCcw, "ccw", "CCW", {}, {}, {}};
  RunGroup trajectories{
      Direction::kNone, "trajectories", "Trajectory", {}, {}, {}};
  bool empty() const {
    return cw.runs.empty() && ccw.runs.empty() && trajectories.runs.empty();
  }
};

// The runs of 'dataset' drawn with 'method' of 'result' ("" or a method
// without a usable estimate: nominal odometry only). CW and CCW errors and
// centres come from 'result' (none when it has no return errors).
RunGroups GroupRuns(const Dataset& dataset,
                    const CalibrationResult& result,
                    const std::string& method);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_RUNS_H_
