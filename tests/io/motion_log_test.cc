// Tests of the relative-motions dataset kind (io/motion_log.h, the
// manifest's relative_motions runs, WriteDataset): on files written by an
// independent numpy writer (tests/test_util/write_motion_session.py), whose
// noise-free motions must be what the one interval model
// (core/relative_motion_model.h) predicts from the truth it was given, and
// on a bit-exact round trip through odocal's writer. The broken files are
// in the corpus of tests/data/bad (dataset_loader_test.cc).
#include "odocal/io/motion_log.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/dataset.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::ShellQuote;
using ::odocal::testing::WriteText;

// Runs the numpy writer into 'dir' with 'flags'; true when it succeeded.
bool WriteWithNumpy(const std::string& dir, const std::string& flags) {
  const std::string command =
      "/usr/bin/python3 " +
      ShellQuote(ODOCAL_TEST_DATA_DIR "/../test_util/write_motion_session.py") +
      " " + ShellQuote(dir) + " " + flags;
  return std::system(command.c_str()) == 0;
}

// The sensor motion the truth of 'dataset' predicts for 'motion'.
Pose2 TruthPrediction(const Dataset& dataset, const RelativeMotion& motion) {
  const internal::WheelScales<double> radii = internal::WheelScalesFromErrors(
      dataset.robot, dataset.truth.e_b, dataset.truth.e_d, dataset.truth.e_s);
  const internal::Pose2T<double> mount{dataset.truth_sensor_mount.x_m,
                                       dataset.truth_sensor_mount.y_m,
                                       dataset.truth_sensor_mount.yaw_rad};
  const internal::Pose2T<double> s = internal::PredictSensorMotion(
      radii, motion.left_rad, motion.right_rad, mount);
  return {s.x_m, s.y_m, s.yaw_rad};
}

// Two runs of 40 noise-free intervals of a lidar at a mount turned by
// -1.55 rad, columns in a random order, CRLF line ends, Python's shortest
// repr for every number, t_s a Unix time: the loader puts every column into
// its field, and the numpy writer's motions are the model's.
TEST(MotionLog, LoadsAnIndependentlyWrittenLidarSession) {
  const std::string dir = MakeTempDir("motions-numpy") + "/lidar";
  ASSERT_TRUE(WriteWithNumpy(dir,
                             "--runs=2 --intervals=40 --shuffle_columns "
                             "--crlf --diameter_left_m=0.15 "
                             "--diameter_right_m=0.152 --e_b=1.03 "
                             "--e_d=0.99 --e_s=1.02 --mount 0.2 -0.07 -1.55"));
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.type, ExperimentType::kRelativeMotions);
  EXPECT_FALSE(dataset.motions_yaw_only);
  EXPECT_EQ(dataset.robot.counts_per_rev, 2.0 * M_PI);
  EXPECT_EQ(dataset.robot.wheel_diameter_left_m, 0.15);
  EXPECT_EQ(dataset.robot.wheel_diameter_right_m, 0.152);
  EXPECT_EQ(dataset.robot.wheelbase_m, 0.385);
  ASSERT_TRUE(dataset.has_truth);
  EXPECT_EQ(dataset.truth.e_b, 1.03);
  EXPECT_EQ(dataset.truth.e_d, 0.99);
  EXPECT_EQ(dataset.truth.e_s, 1.02);
  ASSERT_TRUE(dataset.has_truth_sensor_mount);
  EXPECT_EQ(dataset.truth_sensor_mount.x_m, 0.2);
  EXPECT_EQ(dataset.truth_sensor_mount.y_m, -0.07);
  EXPECT_EQ(dataset.truth_sensor_mount.yaw_rad, -1.55);
  EXPECT_FALSE(dataset.has_truth_gyro_bias);
  EXPECT_TRUE(dataset.warnings.empty());
  ASSERT_EQ(dataset.runs.size(), 2u);
  EXPECT_EQ(dataset.runs[0].id, "drive-01");
  // The numpy writer's first stamp; its intervals last 0.8 s +- 10 %.
  EXPECT_EQ(dataset.runs[0].motions.front().t_s, 1735084800.0);
  // Both computations of the same doubles differ by rounding only: a few
  // ulps of motions below a metre or a radian.
  constexpr double kRoundingTolerance = 1e-12;
  for (const DatasetRun& run : dataset.runs) {
    ASSERT_EQ(run.motions.size(), 40u) << run.id;
    EXPECT_TRUE(run.encoders.empty());
    double last_t_s = -1.0;
    for (const RelativeMotion& motion : run.motions) {
      EXPECT_GT(motion.t_s, last_t_s);
      last_t_s = motion.t_s;
      EXPECT_GE(motion.dt_s, 0.72 - 1e-12);
      EXPECT_LE(motion.dt_s, 0.88 + 1e-12);
      const Pose2 predicted = TruthPrediction(dataset, motion);
      EXPECT_NEAR(motion.sensor_motion.x_m, predicted.x_m, kRoundingTolerance);
      EXPECT_NEAR(motion.sensor_motion.y_m, predicted.y_m, kRoundingTolerance);
      EXPECT_NEAR(
          motion.sensor_motion.yaw_rad, predicted.yaw_rad, kRoundingTolerance);
    }
  }
}

// A gyro: no dx_m, dy_m and no t_s columns, 9 significant digits, a rate
// bias of 3 mrad/s: yaw-only, zeros where the file has nothing, and the
// measured yaw the truth's plus bias * dt.
TEST(MotionLog, LoadsAnIndependentlyWrittenYawOnlySession) {
  const std::string dir = MakeTempDir("motions-numpy") + "/gyro";
  ASSERT_TRUE(WriteWithNumpy(
      dir,
      "--intervals=30 --yaw_only --no_t_s --digits=9 --gyro_bias_rad_s=0.003"));
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  EXPECT_TRUE(dataset.motions_yaw_only);
  ASSERT_TRUE(dataset.has_truth_gyro_bias);
  EXPECT_EQ(dataset.truth_gyro_bias_rad_s, 0.003);
  ASSERT_EQ(dataset.runs.size(), 1u);
  ASSERT_EQ(dataset.runs[0].motions.size(), 30u);
  // 9 significant digits of rotations up to ~3 rad and yaws up to 0.7 rad:
  // each number within 5e-9 relative, the yaw from them within 1e-8 rad.
  constexpr double kNineDigitsTolerance_rad = 1e-8;
  for (const RelativeMotion& motion : dataset.runs[0].motions) {
    EXPECT_EQ(motion.t_s, 0.0);
    EXPECT_EQ(motion.sensor_motion.x_m, 0.0);
    EXPECT_EQ(motion.sensor_motion.y_m, 0.0);
    EXPECT_NEAR(motion.sensor_motion.yaw_rad,
                TruthPrediction(dataset, motion).yaw_rad +
                    dataset.truth_gyro_bias_rad_s * motion.dt_s,
                kNineDigitsTolerance_rad);
  }
}

// Numbers whose shortest text needs 17 digits, 1e-300, a negative zero:
// WriteDataset writes each as the shortest text that reads back to it, with
// and without t_s, with and without position.
TEST(MotionLog, RoundTripsThroughTheWriterBitForBit) {
  for (const bool yaw_only : {false, true}) {
    for (const bool with_t : {false, true}) {
      SCOPED_TRACE(std::string(yaw_only ? "yaw-only" : "lidar") +
                   (with_t ? ", t_s" : ", no t_s"));
      Dataset dataset;
      dataset.name = "round-trip";
      dataset.type = ExperimentType::kRelativeMotions;
      dataset.motions_yaw_only = yaw_only;
      dataset.robot.counts_per_rev = internal::kRadiansPerRev;
      dataset.robot.wheel_diameter_left_m = 0.1 + 0.2;
      dataset.robot.wheel_diameter_right_m = 1.0 / 3.0;
      dataset.robot.wheelbase_m = 0.385;
      dataset.has_truth = true;
      dataset.truth = {1.0 / 7.0 + 1.0, 0.99, 1.01};
      dataset.has_truth_sensor_mount = true;
      dataset.truth_sensor_mount = {0.1, -1e-17, -M_PI};
      dataset.has_truth_gyro_bias = yaw_only;
      dataset.truth_gyro_bias_rad_s = -0.0011000000000000001;
      DatasetRun run;
      run.id = "run one";
      for (int i = 0; i < 3; ++i) {
        RelativeMotion motion;
        motion.t_s = with_t ? 1735084800.1 + 0.8 * i : 0.0;
        motion.dt_s = 0.8 + i * 1e-16 * 3;
        motion.left_rad = i == 0 ? -0.0 : i / 3.0;
        motion.right_rad = std::sqrt(2.0) * i - 1e-300;
        motion.sensor_motion = {yaw_only ? 0.0 : M_PI / 1e3 * i,
                                yaw_only ? 0.0 : -1.0 / 9.0 * i,
                                M_E / 100.0 - i};
        run.motions.push_back(motion);
      }
      dataset.runs.push_back(run);
      const std::string dir = MakeTempDir("motions-round-trip") + "/data";
      std::string error;
      ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
      EXPECT_EQ(testing::ReadFile(dir + "/dataset.yaml").find("counts_per_rev"),
                std::string::npos);
      Dataset loaded;
      ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
      EXPECT_EQ(loaded.type, ExperimentType::kRelativeMotions);
      EXPECT_EQ(loaded.motions_yaw_only, yaw_only);
      EXPECT_EQ(loaded.robot.wheel_diameter_left_m, 0.1 + 0.2);
      EXPECT_EQ(loaded.robot.wheel_diameter_right_m, 1.0 / 3.0);
      EXPECT_EQ(loaded.truth.e_b, 1.0 / 7.0 + 1.0);
      EXPECT_EQ(loaded.truth_sensor_mount.y_m, -1e-17);
      EXPECT_EQ(loaded.truth_sensor_mount.yaw_rad, -M_PI);
      EXPECT_EQ(loaded.has_truth_gyro_bias, yaw_only);
      if (yaw_only) {
        EXPECT_EQ(loaded.truth_gyro_bias_rad_s, -0.0011000000000000001);
      }
      ASSERT_EQ(loaded.runs.size(), 1u);
      EXPECT_EQ(loaded.runs[0].id, "run one");
      ASSERT_EQ(loaded.runs[0].motions.size(), 3u);
      for (size_t i = 0; i < 3; ++i) {
        const RelativeMotion& a = run.motions[i];
        const RelativeMotion& b = loaded.runs[0].motions[i];
        EXPECT_EQ(a.t_s, b.t_s);
        EXPECT_EQ(a.dt_s, b.dt_s);
        EXPECT_EQ(a.left_rad, b.left_rad);
        EXPECT_EQ(a.right_rad, b.right_rad);
        EXPECT_EQ(a.sensor_motion.x_m, b.sensor_motion.x_m);
        EXPECT_EQ(a.sensor_motion.y_m, b.sensor_motion.y_m);
        EXPECT_EQ(a.sensor_motion.yaw_rad, b.sensor_motion.yaw_rad);
      }
    }
  }
}

// counts_per_rev and counter_bits mean nothing to a log of radians: each
// is ignored with one warning naming it, and counts_per_rev is 2 pi.
TEST(MotionLog, IgnoresCountsPerRevWithAWarning) {
  const std::string dir = MakeTempDir("motions-cpr");
  WriteText(dir + "/m.csv", "dt_s,left_rad,right_rad,dyaw_rad\n0.5,1,1.1,0\n");
  WriteText(dir + "/dataset.yaml",
            "format: odocal/1\nrobot:\n  counts_per_rev: 4096\n"
            "  counter_bits: 16\n  wheel_diameter_m: 0.1\n"
            "  wheelbase_m: 0.3\nexperiment: {type: relative_motions}\n"
            "runs:\n  - {id: a, motions: m.csv}\n");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.robot.counts_per_rev, 2.0 * M_PI);
  EXPECT_EQ(dataset.counter_bits, 0);
  ASSERT_EQ(dataset.warnings.size(), 2u);
  EXPECT_NE(dataset.warnings[0].find("robot.counts_per_rev: ignored (line 3)"),
            std::string::npos)
      << dataset.warnings[0];
  EXPECT_NE(dataset.warnings[1].find("robot.counter_bits: ignored"),
            std::string::npos)
      << dataset.warnings[1];
}

// A file named by two runs is read once; both runs hold its intervals.
TEST(MotionLog, ReadsAFileNamedByTwoRunsOnce) {
  const std::string dir = MakeTempDir("motions-shared");
  WriteText(dir + "/m.csv",
            "t_s,dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n"
            "0,0.5,1,1.1,0.05,0.001,0.02\n0.5,0.5,1,1.2,0.05,0.002,0.04\n");
  WriteText(dir + "/dataset.yaml",
            "format: odocal/1\nrobot: {wheel_diameter_m: 0.1, "
            "wheelbase_m: 0.3}\nexperiment: {type: relative_motions}\n"
            "runs:\n  - {id: a, motions: m.csv}\n  - {id: b, motions: "
            "./m.csv}\n");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  ASSERT_EQ(dataset.runs[1].motions.size(), 2u);
  EXPECT_EQ(dataset.runs[1].motions[1].t_s, 0.5);
  EXPECT_EQ(dataset.runs[1].motions[1].sensor_motion.y_m, 0.002);
  EXPECT_EQ(dataset.runs[1].motions[1].sensor_motion.yaw_rad, 0.04);
}

// The bad motions files of the issue, each a directory of tests/data/bad
// that LoadDataset must refuse with its one line (dataset_loader_test.cc)
// and `odocal info` with exit 3 (info_cli_test.cc).
TEST(MotionLog, CorpusCoversEveryBadMotionsClass) {
  for (const char* name : {"motions-nan",
                           "motions-infinite-yaw",
                           "motions-zero-dt",
                           "motions-negative-dt",
                           "motions-backwards-time",
                           "motions-missing-dt-column",
                           "motions-dx-without-dy",
                           "motions-unknown-column",
                           "motions-extra-field",
                           "motions-empty-file",
                           "motions-header-only",
                           "motions-one-column-row",
                           "motions-mixed-kinds"}) {
    EXPECT_TRUE(std::filesystem::is_directory(
        std::string(ODOCAL_TEST_DATA_DIR) + "/bad/" + name))
        << name;
  }
}

}  // namespace
}  // namespace odocal
