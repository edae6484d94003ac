#include "odocal/ros/messages.h"

#include <cmath>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ros/recording.h"

namespace odocal::internal {
namespace {

using ::odocal::testing::RecordedSample;
using ::testing::HasSubstr;

// Poses go through float-free double arithmetic (quaternion and back):
// a few ulps of 1 m and 1 rad.
constexpr double kPoseTolerance_m = 1e-12;
constexpr double kYawTolerance_rad = 1e-12;

RecordedSample Sample() {
  RecordedSample sample;
  sample.t_ns = ::odocal::testing::kRecordingStart_ns + 123'456'789;
  sample.left_rad = 12.5;
  sample.right_rad = -3.25;
  sample.T_w_b = {1.5, -2.25, 2.8};
  return sample;
}

void ExpectPose(const Pose2& expected, const Pose2& actual) {
  EXPECT_NEAR(actual.x_m, expected.x_m, kPoseTolerance_m);
  EXPECT_NEAR(actual.y_m, expected.y_m, kPoseTolerance_m);
  EXPECT_NEAR(actual.yaw_rad, expected.yaw_rad, kYawTolerance_rad);
}

TEST(JointStateAngles, ReadsTheNamedJointsWhereverTheyAre) {
  double left = 0, right = 0;
  std::string error;
  ASSERT_TRUE(
      JointStateAngles(::odocal::testing::JointStateMessage(Sample(), false),
                       "left_wheel",
                       "right_wheel",
                       &left,
                       &right,
                       &error))
      << error;
  EXPECT_EQ(left, 12.5);
  EXPECT_EQ(right, -3.25);
}

TEST(JointStateAngles, MissingJointNamesTheJointsThereAre) {
  double left = 0, right = 0;
  std::string error;
  EXPECT_FALSE(
      JointStateAngles(::odocal::testing::JointStateMessage(Sample(), false),
                       "wheel_left_joint",
                       "right_wheel",
                       &left,
                       &right,
                       &error));
  EXPECT_THAT(error, HasSubstr("no joint 'wheel_left_joint'"));
  EXPECT_THAT(error, HasSubstr("caster_joint, left_wheel, right_wheel"));
}

TEST(HeaderStampNs, ReadsRos2AndRos1StampsExactly) {
  for (const bool ros1 : {false, true}) {
    int64_t t_ns = 0;
    std::string error;
    ASSERT_TRUE(HeaderStampNs(
        ::odocal::testing::JointStateMessage(Sample(), ros1), &t_ns, &error))
        << error;
    EXPECT_EQ(t_ns, Sample().t_ns) << (ros1 ? "ROS 1" : "ROS 2");
  }
}

TEST(HeaderStampNs, MessageWithoutHeaderNamesTheFieldsThereAre) {
  int64_t t_ns = 0;
  std::string error;
  const bag::Value message = ::odocal::testing::Struct(
      "kobuki_msgs/msg/SensorState",
      {{"left_encoder", ::odocal::testing::Integer(3)}});
  EXPECT_FALSE(HeaderStampNs(message, &t_ns, &error));
  EXPECT_THAT(error,
              HasSubstr("no field 'header' in kobuki_msgs/msg/SensorState "
                        "(fields: left_encoder)"));
}

TEST(MessagePose, ZUpAndYUpGiveTheSamePlanarPose) {
  for (const UpAxis up : {UpAxis::kZ, UpAxis::kY}) {
    Pose2 pose;
    std::string error;
    ASSERT_TRUE(MessagePose(::odocal::testing::PoseStampedMessage(Sample(), up),
                            TruthSource::kPoseStamped,
                            up,
                            &pose,
                            &error))
        << error;
    ExpectPose(Sample().T_w_b, pose);
  }
}

TEST(MessagePose, ReadsOdometryPosePose) {
  Pose2 pose;
  std::string error;
  ASSERT_TRUE(MessagePose(::odocal::testing::OdometryMessage(Sample()),
                          TruthSource::kOdometry,
                          UpAxis::kZ,
                          &pose,
                          &error))
      << error;
  ExpectPose(Sample().T_w_b, pose);
}

TEST(TfPoses, SelectsTheParentChildPairIgnoringALeadingSlash) {
  std::vector<StampedPose> poses;
  std::vector<std::string> pairs;
  std::string error;
  ASSERT_TRUE(TfPoses(::odocal::testing::TfMessage(Sample(), "/world", "robot"),
                      "world",
                      "/robot",
                      UpAxis::kZ,
                      &poses,
                      &pairs,
                      &error))
      << error;
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].t_ns, Sample().t_ns);
  ExpectPose(Sample().T_w_b, poses[0].T_w_b);
  EXPECT_EQ(pairs, std::vector<std::string>{"odom -> base_footprint"});
}

}  // namespace
}  // namespace odocal::internal
