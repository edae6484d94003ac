// From a ROS recording (an MCAP file, a rosbag2 directory or .db3 file, a
// ROS 1 .bag) to an odocal Dataset: the wheels from sensor_msgs/JointState
// positions, an integer tick field or a float angle field of any message, or
// nav_msgs/Odometry; the
// ground truth from geometry_msgs/PoseStamped, TF or nav_msgs/Odometry; the
// continuous recording cut into runs at rests, or (relative motions) into
// short intervals of a drifting odometry's or a gyro's (sensor_msgs/Imu)
// motion. What `odocal import`, `odocal bag-info` and
// `calibrate BAG --config=FILE` run (docs/ros.md).
//
// Units & frames: SI units. Wheel angles in radians (JointState), ticks in
// counts; both increase when the wheel drives the robot forward (REP-103).
// Ground-truth poses are read in their parent frame with the up axis the
// config names ('z', or 'y' for Y-up motion capture: the ground plane is
// then x-z and the planar y is -z) and re-expressed in each run's frame
// (start pose (0, 0, 0), x forward, y left, yaw CCW positive). Times are
// int64 nanoseconds (header stamps, or the recorder's log time on request);
// Dataset times are seconds since the first wheel sample. Relative motions:
// the sensor's motion over an interval in its own frame at the interval's
// start (x forward, y left, yaw CCW), a gyro's yaw rate in rad/s about z,
// clock offsets = the sensor's stamp minus the wheels' of the same instant.
#ifndef ODOCAL_ROS_IMPORT_H_
#define ODOCAL_ROS_IMPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal {

// Where the wheel rotations come from.
enum class WheelSource {
  kJointState,  // sensor_msgs/JointState: position[] of two joints, rad.
  kTicks,       // Two integer fields (field paths) of any message, counts.
  kOdometry,    // nav_msgs/Odometry poses inverted with the nominal robot.
  kAngle,       // Two float fields (field paths) of any message: cumulative
                // wheel angles, rad, stored at counts_per_rev (default 2^20).
};
// "joint_state", "ticks", "odometry", "angle".
const char* WheelSourceName(WheelSource source);

// Where the ground-truth poses come from.
enum class TruthSource {
  kNone,         // No ground truth (UMBmark ends from a measured-ends file).
  kPoseStamped,  // geometry_msgs/PoseStamped.
  kTf,           // tf2_msgs/TFMessage: the transform parent_frame -> child.
  kOdometry,     // nav_msgs/Odometry (e.g. a simulator's true pose).
};
// "none", "pose", "tf", "odometry".
const char* TruthSourceName(TruthSource source);

enum class StampSource {
  kHeader,  // header.stamp of the message (of each transform, for TF).
  kLog,     // The recorder's receive time.
};

enum class UpAxis { kZ, kY };

struct WheelConfig {
  WheelSource source = WheelSource::kJointState;
  std::string topic;
  std::string left_joint;   // kJointState.
  std::string right_joint;  // kJointState.
  // kTicks: a field path, "drivers[0].ticks"; kAngle: "drivers[0].travel".
  std::string left_field;
  std::string right_field;  // kTicks, kAngle.
  int counter_bits = 0;     // kTicks: counters wrap at 2^bits; 0: never.
  StampSource stamp = StampSource::kHeader;
};

struct TruthConfig {
  TruthSource source = TruthSource::kNone;
  std::string topic;
  std::string parent_frame;  // kTf: header.frame_id of the transform.
  std::string child_frame;   // kTf: child_frame_id (the robot's base).
  UpAxis up_axis = UpAxis::kZ;
  StampSource stamp = StampSource::kHeader;
  // ground_truth: mount and clock_offset_s; what is not fixed is estimated
  // by the refinement. A fixed clock offset is applied at import: the
  // truth's stamps minus clock_offset_s are the wheels' times, so the
  // imported dataset holds the truth on the wheels' clock (and a fixed
  // offset of 0).
  GroundTruthSensor sensor;
  // A lidar or visual odometry (experiment type relative_motions): the
  // poses of the sensor in its own drifting frame, of which only the
  // motions over short intervals are trusted (docs/ros.md, "Relative
  // motions"). 'sensor' then holds the sensor's mount: a fixed one goes to
  // Dataset::ground_truth_sensor, which the estimator holds; the clock
  // offset (fixed or estimated) is applied at import.
  bool drifts = false;
};

// A gyro (experiment type relative_motions): sensor_msgs/Imu whose
// angular_velocity.z is the robot's yaw rate (rad/s, CCW positive, an
// unknown constant bias), integrated over each interval.
struct GyroConfig {
  std::string topic;  // "" = no gyro.
  StampSource stamp = StampSource::kHeader;
  // The Imu's stamp minus the wheels' stamp of the same instant, s; not
  // fixed: estimated at import from the yaw rates.
  bool clock_offset_fixed = false;
  double clock_offset_s = 0.0;
};

// How the continuous recording is cut into runs (docs/ros.md, "Runs").
struct RunRules {
  // A rest: both wheels move less than still_m (wheel arc, nominal robot)
  // for at least rest_s. A run is the motion between two rests.
  double rest_s = 1.0;
  double still_m = 0.002;
  // Motions with a shorter nominal odometry path are dropped (a nudge, a
  // push to the start line) and reported.
  double min_distance_m = 0.5;
  // UMBmark: a file of tape-measured ends, "run,x_m,y_m[,yaw_rad]", one row
  // per run in recording order (docs/ros.md); "" takes the ends from the
  // ground truth. A relative path is relative to the config file.
  std::string ends_file;
};

// Relative motions: the length of the intervals odocal cuts the recording
// into (consecutive, between the sensor's stamps; docs/ros.md).
constexpr double kDefaultMotionInterval_s = 0.8;

struct ImportConfig {
  std::string name;   // Dataset name; "" = the bag's file name.
  RobotParams robot;  // Nominal parameters.
  // counts_per_rev given in the config; for JointState and angle (radians) it
  // is the resolution the angles are stored at, else
  // kDefaultAngleCountsPerRev.
  bool has_counts_per_rev = false;
  // Skid-steer or tracked robot: the effective wheelbase may be up to 2.5
  // times the geometric one; calibrate widens the refinement's E_b bound to
  // kSkidSteerMaxWheelbaseRatio (refinement.h) unless --e_b_max is given.
  bool skid_steer = false;
  ExperimentType type = ExperimentType::kUmbmark;
  double side_m = 0.0;  // UMBmark square side.
  // Relative motions: each interval runs from a sensor stamp to the first
  // one at least interval_s later.
  double interval_s = kDefaultMotionInterval_s;
  bool has_measurement = false;
  MeasurementNoise measurement;
  WheelConfig wheels;
  TruthConfig truth;  // Relative motions: with drifts, the motion sensor.
  GyroConfig gyro;    // Relative motions: the motion sensor, or none.
  RunRules runs;
  // bags: the recordings of one drive (e.g. the wheels in one, the motion
  // capture in another), their messages merged by time; relative paths are
  // resolved against the config's directory. Empty: the bag is given on the
  // command line (which also replaces these).
  std::vector<std::string> bags;
  std::string path;  // The config file it was read from.

  bool IsValid(std::string* error) const;
};

// Counts per revolution at which JointState and angle-field angles are
// stored when the config gives no counts_per_rev: 2^20, a resolution of
// 6e-6 rad (0.23 um of arc on a 0.075 m wheel radius), far below any wheel
// encoder's and below a float32 angle's own rounding beyond 50 rad.
constexpr double kDefaultAngleCountsPerRev = 1048576.0;

// The file of measured ends the import reads (runs.ends_file): a relative
// path resolved against the directory of the config's file (config.path;
// as given when the config was not read from a file); "" when there is
// none.
std::string ImportEndsFilePath(const ImportConfig& config);

// Reads and validates an import config (YAML, docs/ros.md). Errors are one
// line "<file>: <key>: <what> (line N)"; unknown keys are errors.
bool LoadImportConfig(const std::string& path,
                      ImportConfig* config,
                      std::string* error);

// One run found in the recording.
struct ImportedRun {
  std::string id;
  double start_s = 0.0;  // Dataset time (seconds since the first sample).
  double end_s = 0.0;
  int samples = 0;
  double distance_m = 0.0;  // Nominal odometry path length.
  double turn_rad = 0.0;    // Nominal odometry heading change.
  Direction direction = Direction::kNone;
  bool has_end = false;
  Pose2 end;             // Measured end in the run frame.
  std::string end_from;  // "ground truth", "<ends file>:<line>", "".
};

// What an import found: the segmentation, shown before calibrating.
struct ImportReport {
  std::string format;  // "mcap", "ros2-sqlite3", "ros1", "" (in memory).
  std::string wheel_topic;
  std::string wheel_type;
  int64_t wheel_messages = 0;
  std::string truth_topic;
  int64_t truth_messages = 0;  // Poses used (TF: matching transforms).
  std::vector<ImportedRun> runs;
  // Motions shorter than RunRules::min_distance_m, dropped.
  int dropped_motions = 0;
  // Relative motions (one run, 'runs' its summary): the motion sensor, the
  // clock offset applied (the sensor's stamp minus the wheels', s; when
  // estimated, the yaw rates' correlation at the coarse peak and the R^2 of
  // the fine fit, docs/ros.md), the
  // streams' median sample periods, and the intervals cut and those
  // skipped because they spanned a gap in the sensor's or the wheels'
  // stream.
  bool relative_motions = false;
  std::string sensor;  // "drifting odometry" or "gyro".
  double clock_offset_s = 0.0;
  bool clock_offset_estimated = false;
  double clock_correlation = 0.0;
  double clock_fit = 0.0;
  double sensor_period_s = 0.0;
  double wheel_period_s = 0.0;
  int intervals = 0;
  int skipped_sensor_gaps = 0;
  int skipped_wheel_gaps = 0;
  std::vector<std::string> warnings;  // Fidelity, dropped samples, ...
};

// The segmentation as a table, one line per run, for stderr.
std::string FormatImportReport(const ImportReport& report);

// True when 'path' looks like a ROS recording: a file starting with the MCAP,
// SQLite or ROS 1 bag ("#ROSBAG V", any version) magic bytes, or a
// directory with metadata.yaml (a rosbag2 bag) and no dataset.yaml:
// IsBagFormat(DetectInputFormat(path)) (input.h).
bool IsBagPath(const std::string& path);

// Reads the bag at 'path' with 'config' into 'dataset' (an odocal/1 dataset
// in memory, writable with WriteDataset) and describes the segmentation in
// 'report' (may be null). False + one line naming what is missing and what
// the bag has ("0 messages on /joint_states; JointState topics in this bag:
// /robot/joint_states") on invalid input.
bool ImportBag(const std::string& path,
               const ImportConfig& config,
               Dataset* dataset,
               ImportReport* report,
               std::string* error);

// The same for several recordings of one drive: every bag is read, each
// topic's messages taken from whichever bags hold it and merged by stamp
// (a reading whose stamp repeats another, e.g. a topic recorded in both
// bags, is dropped with a warning, as within one bag). The dataset is named
// after the first bag unless the config names it.
bool ImportBags(const std::vector<std::string>& paths,
                const ImportConfig& config,
                Dataset* dataset,
                ImportReport* report,
                std::string* error);

// One topic of a bag, for `odocal bag-info`.
struct BagTopic {
  std::string topic;
  std::string type;
  int64_t messages = 0;
  int64_t first_ns = 0;  // Log time (the recorder's clock).
  int64_t last_ns = 0;
  // Messages with a std_msgs/Header: the span of their header stamps (the
  // sender's clock), over the messages whose header decoded.
  bool has_header = false;
  int64_t stamped_messages = 0;
  int64_t unstamped_messages = 0;  // Header did not decode.
  int64_t first_stamp_ns = 0;
  int64_t last_stamp_ns = 0;
  // What it can serve as: "wheels (joint_state)", "wheels (odometry,
  // inverted)", "ground truth (pose)", "ground truth (tf)", "gyro
  // (relative motions)", "" (nothing).
  std::vector<std::string> roles;
};

struct BagInfo {
  std::string path;
  std::string format;
  std::vector<BagTopic> topics;
};

// Lists the topics of the bag at 'path'; reads every message once for the
// header stamps (only the header of each message is decoded).
bool DescribeBag(const std::string& path, BagInfo* info, std::string* error);

// The bag-info as JSON ("format": "odocal-bag-info/1"; times as int64 ns:
// first_log_ns / last_log_ns, and first_stamp_ns / last_stamp_ns where the
// topic has header stamps). No trailing newline.
std::string BagInfoToJson(const BagInfo& info);

// What a message type can serve as (BagTopic::roles).
std::vector<std::string> TopicRoles(const std::string& type);

// The bag-info text: one line per topic (log times and header stamps in
// seconds; "-" where the topic has no header), then the time spans.
std::string FormatBagInfo(const BagInfo& info);

}  // namespace odocal

#endif  // ODOCAL_ROS_IMPORT_H_
