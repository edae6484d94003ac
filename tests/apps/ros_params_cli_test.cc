// calibrate --ros_params with the joint and controller flags: the file
// parses as YAML with the names under the controller's ros__parameters.
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using testing::CliResult;
using testing::MakeTempDir;
using testing::RunOdocal;

TEST(RosParamsCli, JointAndControllerFlagsReachTheFile) {
  const std::string path = MakeTempDir("ros-flags") + "/ros.yaml";
  const CliResult result =
      RunOdocal("calibrate " + std::string(ODOCAL_DATASETS_DIR) +
                "/sim-noisy-2m --methods=umbmark --ros_params=" + path +
                " --ros_controller_name=base_controller"
                " --left_wheel_joints=fl_joint,rl_joint"
                " --right_wheel_joints=fr_joint,rr_joint");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const YAML::Node root = YAML::LoadFile(path);
  EXPECT_EQ(
      root["controller_manager"]["ros__parameters"]["base_controller"]["type"]
          .as<std::string>(),
      "diff_drive_controller/DiffDriveController");
  const YAML::Node params = root["base_controller"]["ros__parameters"];
  ASSERT_TRUE(params["left_wheel_names"].IsSequence());
  EXPECT_EQ(params["left_wheel_names"][1].as<std::string>(), "rl_joint");
  EXPECT_EQ(params["right_wheel_names"][0].as<std::string>(), "fr_joint");
  // The dataset's nominal robot: b = 0.385 m, D = 0.150 m (CONTRACT).
  EXPECT_EQ(params["wheel_separation"].as<double>(), 0.385);
  EXPECT_EQ(params["wheel_radius"].as<double>(), 0.075);
}

TEST(RosParamsCli, UnequalJointListsAreAUsageError) {
  const std::string path = MakeTempDir("ros-flags-bad") + "/ros.yaml";
  const CliResult result =
      RunOdocal("calibrate " + std::string(ODOCAL_DATASETS_DIR) +
                "/sim-noisy-2m --methods=umbmark --ros_params=" + path +
                " --left_wheel_joints=a,b --right_wheel_joints=c");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("wheel_joints"), std::string::npos) << result.err;
  EXPECT_FALSE(testing::FileExists(path));
}

}  // namespace
}  // namespace odocal
