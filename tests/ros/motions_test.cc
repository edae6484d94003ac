// Relative motions imported from bags (motions.h through ImportBag): a lidar
// odometry of a sensor mounted at a yaw of 2 rad, in its own odometry frame
// and on a clock 0.7 s ahead, and a gyro with a bias on a clock 0.25 s
// behind, each checked interval by interval against the truth computed
// here. The bags are written by others' code: tests/ros/fixtures/
// motions_spec.py lays out the drive (its own closed-form kinematics) and
// @mcap/core with @foxglove/rosmsg2-serialization writes the MCAP file
// (tests/bag/fixtures/write_mcap.js).
#include "odocal/ros/motions.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/ros_import.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::ReadFile;
using ::odocal::testing::ShellQuote;

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;

// The drive: wheel angular velocities (rad/s) held for a duration (s, a
// multiple of the 20 ms wheel period, so that the wheels' angles are
// linear between their readings): straights, arcs, turns on the spot and a
// stretch backwards, never stopping.
struct Segment {
  double left_rad_s, right_rad_s, duration_s;
};
constexpr Segment kDrive[] = {
    {4, 4, 2.0},     {3, 5, 1.5},      {-2, 2, 2.0},  {5, 2, 1.0},
    {2, 2, 2.5},     {2.5, -2.5, 1.2}, {4, 3, 2.0},   {1, 4, 1.6},
    {5, 5, 1.4},     {-1.5, 1.5, 2.2}, {3, 1, 1.8},   {-2, -2, 1.0},
    {2, 4.5, 2.4},   {3, 3, 1.2},      {3, -3, 0.8},  {4.5, 3.5, 2.0},
    {0.5, 3, 1.6},   {4, 4, 2.2},      {2, 5, 1.4},   {5, 1.5, 2.0},
    {3.5, 3.5, 1.8}, {-1, 2.5, 1.6},   {4, 2.5, 2.0}, {2.5, 4, 2.0},
};
// The true robot (the config gives the nominal 0.075 m radii and 0.385 m
// wheelbase, which the import uses only to find the clock).
constexpr double kLeftRadius_m = 0.0752, kRightRadius_m = 0.0748;
constexpr double kWheelbase_m = 0.39;
const Pose2 kMount{0.2, -0.1, 2.0};  // T_b_s of the lidar.

std::string DriveArgument() {
  std::string out;
  for (const Segment& s : kDrive) {
    char item[64];
    std::snprintf(item,
                  sizeof(item),
                  "%s%g,%g,%g",
                  out.empty() ? "" : ";",
                  s.left_rad_s,
                  s.right_rad_s,
                  s.duration_s);
    out += item;
  }
  return out;
}

double DriveDuration() {
  double total_s = 0.0;
  for (const Segment& s : kDrive) total_s += s.duration_s;
  return total_s;
}

Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m,
          a.y_m + s * b.x_m + c * b.y_m,
          a.yaw_rad + b.yaw_rad};
}

Pose2 Inverse(const Pose2& a) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, -a.yaw_rad};
}

// The truth at t (s since the start): each wheel's angle and the base's
// pose, by the closed-form integral of each segment (speed v and turn rate
// w constant: x += v / w (sin(th + w tau) - sin th), ...), written here
// independently of odocal's chord form.
struct TrueState {
  double left_rad = 0.0, right_rad = 0.0;
  Pose2 T_w_b;
};

TrueState TrueStateAt(double t_s) {
  TrueState state;
  double start_s = 0.0;
  for (const Segment& s : kDrive) {
    const double tau = std::min(std::max(t_s - start_s, 0.0), s.duration_s);
    const double v =
        0.5 * (kLeftRadius_m * s.left_rad_s + kRightRadius_m * s.right_rad_s);
    const double w =
        (kRightRadius_m * s.right_rad_s - kLeftRadius_m * s.left_rad_s) /
        kWheelbase_m;
    Pose2& p = state.T_w_b;
    if (std::abs(w) < 1e-12) {
      p.x_m += v * tau * std::cos(p.yaw_rad);
      p.y_m += v * tau * std::sin(p.yaw_rad);
    } else {
      p.x_m += v / w * (std::sin(p.yaw_rad + w * tau) - std::sin(p.yaw_rad));
      p.y_m -= v / w * (std::cos(p.yaw_rad + w * tau) - std::cos(p.yaw_rad));
    }
    p.yaw_rad += w * tau;
    state.left_rad += s.left_rad_s * tau;
    state.right_rad += s.right_rad_s * tau;
    start_s += s.duration_s;
  }
  return state;
}

// Writes the bag (motions_spec.py + write_mcap.js) and imports it.
class MotionsBag {
 public:
  explicit MotionsBag(const std::string& sensor_args) {
    dir_ = MakeTempDir("ros_motions");
    const std::string log = dir_ + "/writer.log";
    const std::string command =
        "/usr/bin/python3 " + ShellQuote(kRosFixtures + "/motions_spec.py") +
        " " + ShellQuote(dir_ + "/spec.json") +
        " --segments=" + ShellQuote(DriveArgument()) + " " + sensor_args +
        " && " + kNode + " " + ShellQuote(kBagFixtures + "/write_mcap.js") +
        " " + ShellQuote(dir_ + "/spec.json") + " " +
        ShellQuote(dir_ + "/drive.mcap") + " >" + ShellQuote(log) + " 2>&1";
    written_ = std::system(command.c_str()) == 0;
    if (!written_) error_ = ReadFile(log);
  }

  bool Import(const std::string& sensor_config,
              Dataset* dataset,
              ImportReport* report) {
    if (!written_) return false;
    std::ofstream(dir_ + "/import.yaml")
        << "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
           "experiment: {type: relative_motions}\n"
           "wheels: {source: joint_state, topic: /joint_states, "
           "left_joint: left_wheel_joint, right_joint: right_wheel_joint}\n"
        << sensor_config;
    ImportConfig config;
    error_.clear();
    return LoadImportConfig(dir_ + "/import.yaml", &config, &error_) &&
           ImportBag(dir_ + "/drive.mcap", config, dataset, report, &error_);
  }

  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  bool written_ = false;
  std::string error_;
};

// Tolerances. Wheel angles are stored at 2^20 counts per revolution
// (docs/ros.md), each end rounded by at most half a count (3e-6 rad): a
// rotation is within 6e-6 rad. The poses are float64 in the bag and the
// truth is exact: 1e-9 m and rad cover double rounding on 30 m of travel.
constexpr double kRotationTolerance_rad = 1e-5;
constexpr double kMotionTolerance = 1e-9;

// The lidar's readings: every 0.1 s from 0.013 s on the wheels' clock.
bool IsLidarTime(double t_s) {
  const double k = (t_s - 0.013) / 0.1;
  return std::abs(k - std::round(k)) < 1e-6;
}

void ExpectWheels(const RelativeMotion& m) {
  const TrueState a = TrueStateAt(m.t_s), b = TrueStateAt(m.t_s + m.dt_s);
  EXPECT_NEAR(m.left_rad, b.left_rad - a.left_rad, kRotationTolerance_rad)
      << m.t_s;
  EXPECT_NEAR(m.right_rad, b.right_rad - a.right_rad, kRotationTolerance_rad)
      << m.t_s;
}

// The lidar's motion over an interval whose ends are truly 'missed_s'
// after the imported ones: S^-1 T_w_b(t0)^-1 T_w_b(t1) S.
void ExpectSensorMotion(const RelativeMotion& m, double missed_s) {
  const double t0_s = m.t_s + missed_s, t1_s = t0_s + m.dt_s;
  const Pose2 expected = Compose(
      Compose(
          Inverse(kMount),
          Compose(Inverse(TrueStateAt(t0_s).T_w_b), TrueStateAt(t1_s).T_w_b)),
      kMount);
  EXPECT_NEAR(m.sensor_motion.x_m, expected.x_m, kMotionTolerance) << t0_s;
  EXPECT_NEAR(m.sensor_motion.y_m, expected.y_m, kMotionTolerance) << t0_s;
  EXPECT_NEAR(m.sensor_motion.yaw_rad, expected.yaw_rad, kMotionTolerance)
      << t0_s;
}

TEST(ImportMotions, LidarOdometryMountedAt2RadOnItsOwnClock) {
  // Readings dropped: the lidar for 0.6 s from 19.913 s, the wheels for
  // 0.32 s from 29.98 s (gaps of 6 and 16 periods).
  // The same sensor also as PoseStamped at 20 Hz on a clock 1.5 s behind
  // (below).
  MotionsBag bag(
      "--mount=0.2,-0.1,2.0 --odom_start=5,-3,1 "
      "--lidar=/lidar/odom,odometry,10,0.013,0.7 "
      "--lidar=/lidar/pose,pose,20,0.0,-1.5 "
      "--drop=/lidar/odom,20.0,20.5 --drop=/joint_states,30.0,30.3");
  for (const char* clock : {"0.7", "estimate"}) {
    SCOPED_TRACE(clock);
    Dataset dataset;
    ImportReport report;
    ASSERT_TRUE(bag.Import(std::string("ground_truth: {source: odometry, "
                                       "topic: /lidar/odom, drifts: true, "
                                       "clock_offset_s: ") +
                               clock + "}\n",
                           &dataset,
                           &report))
        << bag.error();
    EXPECT_EQ(dataset.type, ExperimentType::kRelativeMotions);
    EXPECT_FALSE(dataset.motions_yaw_only);
    EXPECT_EQ(dataset.robot.counts_per_rev, 2.0 * M_PI);
    EXPECT_FALSE(dataset.ground_truth_sensor.mount_fixed);
    EXPECT_TRUE(dataset.ground_truth_sensor.clock_offset_fixed);
    EXPECT_EQ(dataset.ground_truth_sensor.clock_offset_s, 0.0);
    ASSERT_EQ(dataset.runs.size(), 1u);
    const std::vector<RelativeMotion>& motions = dataset.runs[0].motions;
    EXPECT_EQ(report.intervals, int(motions.size()));
    // The estimated offset: the fit is exact at the truth here (the wheels
    // linear between readings, the poses exact), so within the search's
    // final bracket of 1e-5 s; 1e-4 s leaves room.
    EXPECT_EQ(report.clock_offset_estimated, clock[0] == 'e');
    EXPECT_NEAR(report.clock_offset_s, 0.7, 1e-4);
    // The sensor's readings, on the wheels' clock, less what the offset
    // missed by: where the interval's ends truly are.
    const double missed_s = report.clock_offset_s - 0.7;
    EXPECT_EQ(report.skipped_sensor_gaps, 1);
    EXPECT_GE(report.skipped_wheel_gaps, 1);
    int breaks = 0;
    for (size_t k = 0; k < motions.size(); ++k) {
      const RelativeMotion& m = motions[k];
      const double t0_s = m.t_s + missed_s, t1_s = t0_s + m.dt_s;
      EXPECT_TRUE(IsLidarTime(t0_s) && IsLidarTime(t1_s)) << t0_s;
      EXPECT_NEAR(m.dt_s, 0.8, 1e-9);  // Eight lidar periods, exactly.
      EXPECT_FALSE(t0_s < 20.513 && t1_s > 19.913) << "lidar gap: " << t0_s;
      EXPECT_FALSE(m.t_s < 30.3 && m.t_s + m.dt_s > 29.98) << "wheel gap";
      if (k > 0 &&
          std::abs(motions[k - 1].t_s + motions[k - 1].dt_s - m.t_s) > 1e-9) {
        ++breaks;  // Consecutive except across the two gaps.
      }
      // The wheels at the imported ends; the sensor's motion between its
      // readings.
      ExpectWheels(m);
      ExpectSensorMotion(m, missed_s);
    }
    EXPECT_EQ(breaks, 2);
    // From the first lidar reading to the drive's end, less the gaps
    // (0.6 s + 0.32 s) and at most one interval lost at each gap and at
    // the end (0.8 s each, plus the interval cut at each).
    EXPECT_NEAR(motions.front().t_s + missed_s, 0.013, 1e-9);
    EXPECT_GE(int(motions.size()),
              int((DriveDuration() - 0.013 - 0.92) / 0.8) - 5);
    // By hand, inside the segment at 2 rad/s on both wheels (6.5..9 s):
    // the base turns dth = w dt along an arc of chord c = 2 (v / w)
    // sin(dth / 2) in the direction dth / 2, and a sensor at lever arm l
    // and yaw alpha sees R(-alpha) (c (cos, sin)(dth / 2) + (R(dth) - I) l)
    // and the same dth.
    int straight = 0;
    for (const RelativeMotion& m : motions) {
      const double t0_s = m.t_s + missed_s;
      if (t0_s < 6.5 || t0_s + m.dt_s > 9.0) continue;
      const double v = 0.5 * (kLeftRadius_m + kRightRadius_m) * 2.0;
      const double w = (kRightRadius_m - kLeftRadius_m) * 2.0 / kWheelbase_m;
      const double dth = w * m.dt_s, c = 2.0 * v / w * std::sin(0.5 * dth);
      const double px = c * std::cos(0.5 * dth) +
                        (std::cos(dth) - 1.0) * kMount.x_m -
                        std::sin(dth) * kMount.y_m;
      const double py = c * std::sin(0.5 * dth) + std::sin(dth) * kMount.x_m +
                        (std::cos(dth) - 1.0) * kMount.y_m;
      const double ca = std::cos(kMount.yaw_rad), sa = std::sin(kMount.yaw_rad);
      EXPECT_NEAR(m.sensor_motion.x_m, ca * px + sa * py, kMotionTolerance);
      EXPECT_NEAR(m.sensor_motion.y_m, -sa * px + ca * py, kMotionTolerance);
      EXPECT_NEAR(m.sensor_motion.yaw_rad, dth, kMotionTolerance);
      ++straight;
    }
    EXPECT_GE(straight, 2);
  }
  // A fixed mount goes into the dataset (for the estimator to hold).
  Dataset dataset;
  ImportReport report;
  ASSERT_TRUE(
      bag.Import("ground_truth: {source: pose, topic: /lidar/pose, "
                 "drifts: true, mount: {x_m: 0.2, y_m: -0.1, "
                 "yaw_rad: 2.0}}\n",
                 &dataset,
                 &report))
      << bag.error();
  EXPECT_TRUE(dataset.ground_truth_sensor.mount_fixed);
  EXPECT_EQ(dataset.ground_truth_sensor.mount.x_m, 0.2);
  EXPECT_EQ(dataset.ground_truth_sensor.mount.y_m, -0.1);
  EXPECT_EQ(dataset.ground_truth_sensor.mount.yaw_rad, 2.0);
  EXPECT_NEAR(report.clock_offset_s, -1.5, 1e-4);  // As above.
  ASSERT_FALSE(dataset.runs.empty());
  for (const RelativeMotion& m : dataset.runs[0].motions) {
    ExpectWheels(m);
    ExpectSensorMotion(m, report.clock_offset_s + 1.5);
  }
}

TEST(ImportMotions, GyroWithABiasOnItsOwnClock) {
  // 50 Hz at 10 ms past each 20 ms: every change of the wheel speeds (at a
  // multiple of 20 ms) falls midway between two readings, where the
  // trapezoid rule integrates a step exactly.
  constexpr double kBias_rad_s = 0.01;
  MotionsBag bag("--imu=/imu,50,0.01,0.01,-0.25");
  for (const char* clock : {"-0.25", "estimate"}) {
    SCOPED_TRACE(clock);
    Dataset dataset;
    ImportReport report;
    ASSERT_TRUE(bag.Import(
        std::string("gyro: {topic: /imu, clock_offset_s: ") + clock + "}\n",
        &dataset,
        &report))
        << bag.error();
    EXPECT_TRUE(dataset.motions_yaw_only);
    EXPECT_EQ(report.sensor, "gyro");
    EXPECT_NEAR(report.clock_offset_s, -0.25, 1e-4);  // As the lidar's.
    const double missed_s = report.clock_offset_s + 0.25;
    ASSERT_EQ(dataset.runs.size(), 1u);
    const std::vector<RelativeMotion>& motions = dataset.runs[0].motions;
    ASSERT_GE(int(motions.size()), int(DriveDuration() / 0.8) - 2);
    for (size_t k = 0; k < motions.size(); ++k) {
      const RelativeMotion& m = motions[k];
      const double t0_s = m.t_s + missed_s;
      EXPECT_NEAR(m.dt_s, 0.8, 1e-9);  // 40 readings.
      if (k > 0) {
        EXPECT_NEAR(motions[k - 1].t_s + motions[k - 1].dt_s, m.t_s, 1e-9);
      }
      ExpectWheels(m);
      // The true turn plus the bias over the interval (1e-9: the float64
      // rates summed over 40 readings).
      const double turn_rad = TrueStateAt(t0_s + m.dt_s).T_w_b.yaw_rad -
                              TrueStateAt(t0_s).T_w_b.yaw_rad;
      EXPECT_NEAR(m.sensor_motion.yaw_rad,
                  turn_rad + kBias_rad_s * m.dt_s,
                  kMotionTolerance)
          << t0_s;
      EXPECT_EQ(m.sensor_motion.x_m, 0.0);
      EXPECT_EQ(m.sensor_motion.y_m, 0.0);
    }
  }
}

// One steady arc: the yaw rate never changes, so the clock offset cannot
// be estimated; refused naming the key (the same readings import with the
// offset given). Readings made here, no bag.
TEST(ImportMotions, AClockTheYawRatesCannotShowIsRefused) {
  ImportConfig config;
  config.name = "steady";
  config.robot.wheel_diameter_left_m = config.robot.wheel_diameter_right_m =
      0.15;
  config.robot.wheelbase_m = 0.385;
  config.robot.counts_per_rev = kDefaultAngleCountsPerRev;
  config.type = ExperimentType::kRelativeMotions;
  config.wheels.topic = "/joint_states";
  config.truth.source = TruthSource::kOdometry;
  config.truth.topic = "/lidar/odom";
  config.truth.drifts = true;
  std::vector<EncoderSample> log;
  for (int k = 0; k <= 1000; ++k) {  // 3 and 5 rad/s for 20 s.
    const double t_s = 0.02 * k;
    log.push_back({t_s,
                   std::llround(3.0 * t_s / (2 * M_PI) * 1048576.0),
                   std::llround(5.0 * t_s / (2 * M_PI) * 1048576.0)});
  }
  internal::MotionSensorReadings sensor;
  sensor.key = "ground_truth";
  sensor.topic = "/lidar/odom";
  const double v = 0.075 * 4.0, w = 0.075 * 2.0 / 0.385;
  for (int k = 0; k < 200; ++k) {
    const double t_s = 0.1 * k;
    sensor.poses.push_back({int64_t(k) * 100'000'000,
                            {v / w * std::sin(w * t_s),
                             v / w * (1.0 - std::cos(w * t_s)),
                             w * t_s}});
  }
  Dataset dataset;
  ImportReport report;
  std::string error;
  EXPECT_FALSE(internal::AssembleMotions(
      config, log, 0, sensor, &dataset, &report, &error));
  EXPECT_THAT(error,
              ::testing::StartsWith("ground_truth.clock_offset_s: estimate: "
                                    "the wheels' yaw rate hardly varies"));
  config.truth.sensor.clock_offset_fixed = true;
  ASSERT_TRUE(internal::AssembleMotions(
      config, log, 0, sensor, &dataset, &report, &error))
      << error;
  EXPECT_EQ(report.intervals, 24);  // [0, 0.8], ... [18.4, 19.2].
}

}  // namespace
}  // namespace odocal
