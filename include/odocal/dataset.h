// A calibration dataset: the robot, the experiment and its runs, as loaded
// from an odocal dataset directory (dataset.yaml, CONTRACT) or an OptiOdom
// recording directory.
//
// Units & frames: SI units. Every pose is in its run's frame: the robot's
// pose at the start of the run (0, 0, 0), x forward, y left, yaw CCW
// positive. Encoder counts are cumulative and count up when the wheel drives
// the robot forward.
#ifndef ODOCAL_DATASET_H_
#define ODOCAL_DATASET_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/types.h"

namespace odocal {

// One interval of a relative-motions run (CONTRACT, "Relative motions"): what
// the wheels turned and what a sensor mounted on the robot (a scan matcher's
// lidar, a visual odometry's camera, a gyro) measured over the same interval.
struct RelativeMotion {
  double t_s = 0.0;   // Start of the interval, s (0 when the file has no t_s).
  double dt_s = 0.0;  // Duration, s (> 0).
  // Wheel rotations over the interval, radians, forward positive
  // (fractional; a wheel angle, not a count).
  double left_rad = 0.0;
  double right_rad = 0.0;
  // The sensor's motion T_s0_s1 over the interval, in the sensor's frame at
  // its start (x forward, y left, yaw CCW). Yaw-only datasets
  // (Dataset::motions_yaw_only: an integrated gyro) leave x_m, y_m at 0.
  Pose2 sensor_motion;
};

struct DatasetRun {
  std::string id;
  Direction direction = Direction::kNone;  // kCw / kCcw for UMBmark runs.
  // Cumulative counts. For a UMBmark run without a log these are the
  // commanded counts of the square (CONVENTIONS §7) and 'encoders_commanded'
  // is true.
  std::vector<EncoderSample> encoders;
  bool encoders_commanded = false;
  // Measured final pose in the run frame.
  bool has_end = false;
  bool has_end_yaw = false;
  Pose2 end;
  // Ground-truth trajectory (trajectory experiments; OptiOdom recordings).
  std::vector<TrajectorySample> ground_truth;
  // The intervals of a relative-motions run, in time order; 'encoders' and
  // 'ground_truth' are empty.
  std::vector<RelativeMotion> motions;
};

enum class ExperimentType { kUmbmark, kTrajectories, kRelativeMotions };

// How the ground truth relates to the robot (CONTRACT, "Ground truth from a
// sensor mounted anywhere, on its own clock"). The ground truth is the pose
// of a sensor s (a motion-capture body, a lidar) rigidly mounted at
// S = T_b_s in the base frame b: lever arm (x_m, y_m) in b, yaw_rad the yaw
// of s relative to b (CCW positive, any value in [-pi, pi)). The refinement
// estimates what is not fixed, where the data observe it.
struct GroundTruthSensor {
  bool mount_fixed = false;
  Pose2 mount;  // T_b_s; used when mount_fixed.
  // The truth's stamp minus the wheels' stamp of the same instant, seconds.
  bool clock_offset_fixed = false;
  double clock_offset_s = 0.0;  // Used when clock_offset_fixed.
};
// "umbmark", "trajectories", "relative_motions".
const char* ExperimentTypeName(ExperimentType type);

// Standard deviations of the end-pose measurement; <= 0 means unknown.
struct MeasurementNoise {
  double position_std_m = 0.0;
  double yaw_std_rad = 0.0;
};

struct Dataset {
  std::string name;
  std::string source_path;  // Directory it was loaded from.
  std::string format;       // "odocal/1" or "optiodom".
  // Nominal parameters. A relative-motions dataset counts wheel rotation in
  // radians: its counts_per_rev is 2 pi (CONTRACT: the file needs none).
  RobotParams robot;
  int counter_bits = 0;  // 0: counters do not wrap.
  ExperimentType type = ExperimentType::kUmbmark;
  double side_m = 0.0;  // UMBmark square side.
  // Commanded speed and sample period, used only to generate the commanded
  // counts of runs without encoder logs.
  double speed_mps = 0.2;
  double dt_s = 0.1;
  bool has_measurement = false;
  MeasurementNoise measurement;
  // The ground-truth sensor's mount and clock (trajectory experiments).
  GroundTruthSensor ground_truth_sensor;
  // A skid-steer or tracked robot: its effective wheelbase may reach
  // kSkidSteerMaxWheelbaseRatio times the nominal one (docs/ros.md).
  bool skid_steer = false;
  // Relative motions only: the sensor measures yaw alone (no dx_m, dy_m
  // columns: an integrated gyro), with an unknown constant yaw-rate bias.
  bool motions_yaw_only = false;
  std::vector<DatasetRun> runs;
  // Known systematic errors (simulated data): reported, never used.
  bool has_truth = false;
  ErrorParams truth;
  DiameterModel truth_model = DiameterModel::kAvg;
  // Simulated relative motions (truth.sensor_mount, truth.gyro_bias_rad_s):
  // the true mount T_b_s of the motions' sensor and, for a yaw-only sensor,
  // its true yaw-rate bias (rad/s, the sensor's rate minus the robot's).
  // Reported, never used.
  bool has_truth_sensor_mount = false;
  Pose2 truth_sensor_mount;
  bool has_truth_gyro_bias = false;
  double truth_gyro_bias_rad_s = 0.0;
  // Non-fatal findings of the loader (e.g. an unknown top-level key of
  // dataset.yaml), one line each; apps print them to stderr.
  std::vector<std::string> warnings;
};

// The cumulative counts of 'run': its encoder log or, for a CW/CCW run
// without one, the commanded square of the dataset
// (CommandedSquareCounts(dataset.robot, side_m, direction, speed_mps, dt_s),
// CONVENTIONS §6/§7), generated into '*storage'. LoadDataset already fills
// DatasetRun::encoders with those counts, so only a Dataset built in memory
// needs the generation. Returns nullptr and sets 'error' ("run <id>: ...",
// when not null) when the run has no log and no square can be generated.
// 'storage' must not be null.
const std::vector<EncoderSample>* RunCounts(const Dataset& dataset,
                                            const DatasetRun& run,
                                            std::vector<EncoderSample>* storage,
                                            std::string* error);

// What `odocal info` reports of each run, computed from its logs.
struct RunSummary {
  // Encoder samples, or the intervals of a relative-motions run.
  size_t samples = 0;
  // The log's last stamp minus its first (relative motions: the sum of the
  // intervals' dt_s), seconds.
  double duration_s = 0.0;
  // The nominal robot's path length, metres: OdometryPathLengthM (odometry.h)
  // of the encoder log; for relative motions the sum over the intervals of
  // |D_L theta_L + D_R theta_R| / 4 (the wheel rotations in rad).
  double distance_m = 0.0;
  // Relative motions only (0 otherwise): the nominal robot's turn, the sum
  // of |D_R theta_R - D_L theta_L| / (2 b); what the sensor measured, the
  // sum of |(dx_m, dy_m)| (0 for yaw only) and of |dyaw_rad|.
  double turn_rad = 0.0;
  double sensor_distance_m = 0.0;
  double sensor_turn_rad = 0.0;
};

struct DatasetSummary {
  int num_cw = 0;                // Runs with direction cw.
  int num_ccw = 0;               // ... and ccw.
  std::vector<RunSummary> runs;  // One per Dataset::runs, in its order.
};

// The summary of 'dataset' with its nominal robot (no check: a dataset as
// LoadDataset returns it).
DatasetSummary SummariseDataset(const Dataset& dataset);

struct LoadOptions {
  // The run files that dataset.yaml names must resolve inside the dataset
  // directory (no absolute path, ".." or symbolic link leading out of it);
  // true reads them wherever they are. Messages never quote the content of a
  // file outside the directory.
  bool allow_outside = false;
};

// Loads and validates a dataset directory: an odocal dataset (dataset.yaml)
// or an OptiOdom recording (<id>_metadata.csv + <id>_run-NN.csv), detected
// automatically; 'path' may also name the dataset.yaml or the metadata file.
// On failure returns false and sets 'error' (when not null) to one line that
// names the file, the line or key, and what is wrong; it quotes at most 40
// characters of a file, escaped. Size limits (dataset.yaml 1 MiB, each CSV
// 256 MiB, an OptiOdom metadata file 1 MiB) are checked before reading; a CSV
// named by several runs is read once (docs/datasets.md).
bool LoadDataset(const std::string& path,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error);
// The same with the default LoadOptions.
bool LoadDataset(const std::string& path, Dataset* dataset, std::string* error);

// Writes 'dataset' as an odocal dataset directory: dataset.yaml and one
// <run id>.csv per run with a (non-commanded) encoder log or, for a
// relative-motions dataset, its motions log (docs/datasets.md). All files are
// written to temporaries first and renamed only when all are written
// (odocal/files.h). Creates 'dir' if needed. On failure returns false and
// sets 'error' (when not null) to one line naming the file.
bool WriteDataset(const Dataset& dataset,
                  const std::string& dir,
                  std::string* error);

}  // namespace odocal

#endif  // ODOCAL_DATASET_H_
