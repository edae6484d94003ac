// The recording -> runs -> dataset step, on simulated sessions with known
// errors: the import must find every run, its direction and end, and
// calibrate must recover the injected E_b and E_d through it.
#include "odocal/ros/runs.h"

#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "odocal/refinement.h"
#include "odocal/ros/messages.h"
#include "odocal/ros/wheel_logs.h"
#include "ros/recording.h"
#include "test_util/cli.h"

namespace odocal::internal {
namespace {

using ::odocal::testing::RecordedSample;
using ::testing::HasSubstr;

constexpr double kDt_s = 0.1;    // The simulator's sample period.
constexpr double kRest_s = 3.0;  // Standing still between runs.
// Noise-free simulation, exact ground truth: the refinement is exact
// (CONVENTIONS §8: error < 1e-12); JointState angles round-trip to the same
// counts. What is left is the solver's convergence tolerance.
constexpr double kRatioTolerance = 1e-6;

// The recording as the messages a driver and a mocap system publish, read
// back through messages.h and wheel_logs.h as ImportBag does.
struct Decoded {
  std::vector<EncoderSample> log;
  std::vector<TrajectorySample> truth_w;
};

Decoded Decode(const std::vector<RecordedSample>& recording, UpAxis up) {
  std::vector<WheelReading> wheels;
  std::vector<StampedPose> truth;
  for (const RecordedSample& sample : recording) {
    WheelReading reading;
    StampedPose pose;
    std::string error;
    const bag::Value joints =
        ::odocal::testing::JointStateMessage(sample, false);
    const bag::Value mocap = ::odocal::testing::PoseStampedMessage(sample, up);
    EXPECT_TRUE(
        HeaderStampNs(joints, &reading.t_ns, &error) &&
        JointStateAngles(joints,
                         "left_wheel",
                         "right_wheel",
                         &reading.left_rad,
                         &reading.right_rad,
                         &error) &&
        HeaderStampNs(mocap, &pose.t_ns, &error) &&
        MessagePose(mocap, TruthSource::kPoseStamped, up, &pose.T_w_b, &error))
        << error;
    wheels.push_back(reading);
    truth.push_back(pose);
  }
  Decoded out;
  const int64_t t0 = wheels[0].t_ns;
  std::string error;
  EXPECT_TRUE(CountsFromAngles(
      wheels, PaperRobot().counts_per_rev, t0, &out.log, &error))
      << error;
  for (const StampedPose& pose : truth) {
    out.truth_w.push_back({double(pose.t_ns - t0) * 1e-9, pose.T_w_b});
  }
  return out;
}

void ExpectRecovers(const Dataset& dataset, double e_b, double e_d) {
  CalibrationOptions options;
  options.methods = {"refined"};
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, options, &result, &error)) << error;
  const MethodEstimate* refined = result.Find("refined");
  ASSERT_NE(refined, nullptr);
  ASSERT_TRUE(refined->usable) << refined->reason;
  EXPECT_NEAR(refined->e_b, e_b, kRatioTolerance);
  EXPECT_NEAR(refined->e_d, e_d, kRatioTolerance);
}

TEST(FindMotions, FindsEveryRunBetweenRests) {
  const Dataset session =
      ::odocal::testing::SimulatedSession(0.99, 1.01, 1.0, 3);
  const Decoded decoded = Decode(
      ::odocal::testing::RecordSession(session, kRest_s, kDt_s), UpAxis::kZ);
  const auto motions = FindMotions(decoded.log, PaperRobot(), RunRules());
  ASSERT_EQ(motions.size(), session.runs.size());
  for (size_t i = 0; i < motions.size(); ++i) {
    // Each motion spans the run's samples, from the rest before it to the
    // rest after it.
    EXPECT_EQ(motions[i].end - motions[i].begin + 1,
              session.runs[i].encoders.size())
        << i;
  }
}

TEST(AssembleDataset, UmbmarkSessionWithMocapRecoversTheErrors) {
  for (const UpAxis up : {UpAxis::kZ, UpAxis::kY}) {
    const Dataset session =
        ::odocal::testing::SimulatedSession(0.985, 1.008, 2.0, 3);
    const Decoded decoded =
        Decode(::odocal::testing::RecordSession(session, kRest_s, kDt_s), up);
    ImportConfig config = ::odocal::testing::SessionConfig(2.0);
    config.truth.up_axis = up;
    Dataset dataset;
    ImportReport report;
    std::string error;
    ASSERT_TRUE(AssembleDataset(config,
                                decoded.log,
                                decoded.truth_w,
                                nullptr,
                                &dataset,
                                &report,
                                &error))
        << error;
    ASSERT_EQ(dataset.runs.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(dataset.runs[i].direction, session.runs[i].direction) << i;
      EXPECT_NEAR(dataset.runs[i].end.x_m, session.runs[i].end.x_m, 1e-9);
      EXPECT_NEAR(dataset.runs[i].end.y_m, session.runs[i].end.y_m, 1e-9);
    }
    EXPECT_EQ(report.runs[3].end_from, "ground truth");
    ExpectRecovers(dataset, 0.985, 1.008);
  }
}

TEST(AssembleDataset, MeasuredEndsFileGivesTheEnds) {
  const Dataset session =
      ::odocal::testing::SimulatedSession(1.012, 0.994, 2.0, 2);
  const Decoded decoded = Decode(
      ::odocal::testing::RecordSession(session, kRest_s, kDt_s), UpAxis::kZ);
  // The tape-measured ends: the simulator's true ends, written by hand.
  const std::string dir = ::odocal::testing::MakeTempDir("ros_ends");
  const std::string path = dir + "/ends.csv";
  {
    std::ofstream out(path);
    out << "# tape, cm precision would do\nrun,x_m,y_m\n";
    for (size_t i = 0; i < session.runs.size(); ++i) {
      out.precision(17);
      out << i + 1 << "," << session.runs[i].end.x_m << ","
          << session.runs[i].end.y_m << "\n";
    }
  }
  std::vector<MeasuredEnd> ends;
  std::string error;
  ASSERT_TRUE(ReadMeasuredEnds(path, &ends, &error)) << error;
  ImportConfig config = ::odocal::testing::SessionConfig(2.0);
  config.truth = TruthConfig();
  config.runs.ends_file = path;
  Dataset dataset;
  ASSERT_TRUE(AssembleDataset(
      config, decoded.log, {}, &ends, &dataset, nullptr, &error))
      << error;
  EXPECT_FALSE(dataset.runs[0].has_end_yaw);
  ExpectRecovers(dataset, 1.012, 0.994);

  ends.pop_back();
  EXPECT_FALSE(AssembleDataset(
      config, decoded.log, {}, &ends, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("3 measured ends for 4 runs"));
}

TEST(AssembleDataset, SkidSteerNeedsTheWiderWheelbaseBound) {
  // A skid-steer robot turns as if its wheels were 1.8 times further apart.
  // The default box (E_b <= 1.25) cannot hold it; the skid-steer bound can.
  const Dataset session =
      ::odocal::testing::SimulatedSession(1.8, 1.004, 2.0, 2);
  const Decoded decoded = Decode(
      ::odocal::testing::RecordSession(session, kRest_s, kDt_s), UpAxis::kZ);
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(AssembleDataset(::odocal::testing::SessionConfig(2.0),
                              decoded.log,
                              decoded.truth_w,
                              nullptr,
                              &dataset,
                              nullptr,
                              &error))
      << error;
  CalibrationOptions options;
  options.methods = {"refined"};
  CalibrationResult narrow;
  ASSERT_TRUE(Calibrate(dataset, options, &narrow, &error)) << error;
  EXPECT_FALSE(narrow.Find("refined")->usable);
  options.refinement.box.e_b_max = kSkidSteerMaxWheelbaseRatio;
  CalibrationResult wide;
  ASSERT_TRUE(Calibrate(dataset, options, &wide, &error)) << error;
  const MethodEstimate* refined = wide.Find("refined");
  ASSERT_TRUE(refined->usable) << refined->reason;
  EXPECT_NEAR(refined->e_b, 1.8, kRatioTolerance);
  EXPECT_NEAR(refined->e_d, 1.004, kRatioTolerance);
}

TEST(ReadMeasuredEnds, RunsMustBeNumberedInOrder) {
  const std::string dir = ::odocal::testing::MakeTempDir("ros_ends_order");
  std::ofstream(dir + "/ends.csv") << "run,x_m,y_m\n1,0.1,0.2\n3,0.1,0.2\n";
  std::vector<MeasuredEnd> ends;
  std::string error;
  EXPECT_FALSE(ReadMeasuredEnds(dir + "/ends.csv", &ends, &error));
  EXPECT_THAT(error, HasSubstr("ends.csv:3: run: expected 2"));
}

TEST(AssembleDataset, TrajectoriesCarryTheTruthInTheRunFrame) {
  const Dataset session =
      ::odocal::testing::SimulatedSession(0.99, 1.01, 2.0, 1);
  const auto recording =
      ::odocal::testing::RecordSession(session, kRest_s, kDt_s);
  const Decoded decoded = Decode(recording, UpAxis::kZ);
  ImportConfig config = ::odocal::testing::SessionConfig(2.0);
  config.type = ExperimentType::kTrajectories;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(AssembleDataset(
      config, decoded.log, decoded.truth_w, nullptr, &dataset, nullptr, &error))
      << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  const DatasetRun& second = dataset.runs[1];
  EXPECT_EQ(second.direction, Direction::kNone);
  ASSERT_GE(second.ground_truth.size(), 2u);
  // The run frame: the truth starts at the origin and ends at the run's
  // true end relative to its start (the simulator's end of that run).
  EXPECT_NEAR(second.ground_truth.front().T_w_b.x_m, 0.0, 1e-12);
  EXPECT_NEAR(
      second.ground_truth.back().T_w_b.x_m, session.runs[1].end.x_m, 1e-9);
  EXPECT_NEAR(
      second.ground_truth.back().T_w_b.y_m, session.runs[1].end.y_m, 1e-9);
  // A CCW square turns about +2 pi (the true robot over-turns: E_b < 1):
  // the yaw is unwrapped along the path, not wrapped back near 0.
  EXPECT_GT(second.ground_truth.back().T_w_b.yaw_rad, 1.9 * M_PI);
  EXPECT_LT(second.ground_truth.back().T_w_b.yaw_rad, 2.2 * M_PI);
}

TEST(AssembleDataset, RefusesARecordingWithoutMotion) {
  std::vector<EncoderSample> log;
  for (int i = 0; i < 50; ++i) log.push_back({0.1 * i, 0, 0});
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(AssembleDataset(::odocal::testing::SessionConfig(2.0),
                               log,
                               {},
                               nullptr,
                               &dataset,
                               nullptr,
                               &error));
  EXPECT_THAT(error, HasSubstr("no run found: 50 wheel samples over 4.9 s"));
}

TEST(AssembleDataset, RefusesAUmbmarkRunThatDoesNotTurnAFullSquare) {
  // One straight 2 m drive between two rests.
  std::vector<EncoderSample> log;
  for (int i = 0; i < 30; ++i) log.push_back({0.1 * i, 0, 0});
  for (int i = 1; i <= 100; ++i) {
    log.push_back({3.0 + 0.1 * i, i * 424, i * 424});
  }
  for (int i = 1; i <= 30; ++i) log.push_back({13.0 + 0.1 * i, 42400, 42400});
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(AssembleDataset(::odocal::testing::SessionConfig(2.0),
                               log,
                               {},
                               nullptr,
                               &dataset,
                               nullptr,
                               &error));
  EXPECT_THAT(error, HasSubstr(": turns 0 deg by the nominal odometry"));
}

TEST(AssembleDataset, MissingTruthAtARunStartIsNamed) {
  const Dataset session = ::odocal::testing::SimulatedSession(1.0, 1.0, 1.0, 1);
  const Decoded decoded = Decode(
      ::odocal::testing::RecordSession(session, kRest_s, kDt_s), UpAxis::kZ);
  std::vector<TrajectorySample> late(decoded.truth_w.begin() + 100,
                                     decoded.truth_w.end());
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(AssembleDataset(::odocal::testing::SessionConfig(1.0),
                               decoded.log,
                               late,
                               nullptr,
                               &dataset,
                               nullptr,
                               &error));
  EXPECT_THAT(error,
              HasSubstr("no ground-truth pose within 0.5 s of the run 1"));
}

}  // namespace
}  // namespace odocal::internal
