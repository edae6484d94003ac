#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/ros_import.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

TEST(IsBagPath, KnowsTheThreeFormatsByTheirMagicAndRosbag2Directories) {
  const std::string dir = ::odocal::testing::MakeTempDir("ros_is_bag");
  std::ofstream(dir + "/a.mcap", std::ios::binary) << "\x89MCAP0\r\n....";
  std::ofstream(dir + "/b.db3", std::ios::binary)
      << std::string("SQLite format 3\0", 16) << "....";
  std::ofstream(dir + "/c.bag", std::ios::binary) << "#ROSBAG V2.0\n....";
  std::ofstream(dir + "/d.csv") << "t_s,left_ticks,right_ticks\n";
  EXPECT_TRUE(IsBagPath(dir + "/a.mcap"));
  EXPECT_TRUE(IsBagPath(dir + "/b.db3"));
  EXPECT_TRUE(IsBagPath(dir + "/c.bag"));
  EXPECT_FALSE(IsBagPath(dir + "/d.csv"));
  EXPECT_FALSE(IsBagPath(dir + "/missing.mcap"));
  EXPECT_FALSE(IsBagPath(dir));  // No metadata.yaml.
  std::ofstream(dir + "/metadata.yaml") << "rosbag2_bagfile_information:\n";
  EXPECT_TRUE(IsBagPath(dir));
  std::ofstream(dir + "/dataset.yaml") << "format: odocal/1\n";
  EXPECT_FALSE(IsBagPath(dir));  // An odocal dataset wins.
}

TEST(TopicRoles, NamesWhatEachStandardTypeCanServeAs) {
  EXPECT_EQ(TopicRoles("sensor_msgs/msg/JointState"),
            std::vector<std::string>{"wheels (joint_state)"});
  EXPECT_EQ(TopicRoles("sensor_msgs/JointState"),
            std::vector<std::string>{"wheels (joint_state)"});
  EXPECT_EQ(TopicRoles("nav_msgs/msg/Odometry").size(), 2u);
  EXPECT_EQ(TopicRoles("tf2_msgs/msg/TFMessage"),
            std::vector<std::string>{"ground truth (tf)"});
  EXPECT_EQ(TopicRoles("sensor_msgs/msg/Imu"),
            std::vector<std::string>{"gyro (relative motions)"});
  EXPECT_TRUE(TopicRoles("std_msgs/msg/String").empty());
}

TEST(FormatImportReport, OneLinePerRunWithDirectionAndEnd) {
  ImportReport report;
  report.wheel_topic = "/joint_states";
  report.wheel_type = "sensor_msgs/msg/JointState";
  report.wheel_messages = 1200;
  ImportedRun run;
  run.id = "run-01";
  run.direction = Direction::kCw;
  run.start_s = 3.0;
  run.end_s = 45.5;
  run.samples = 426;
  run.distance_m = 8.0;
  run.turn_rad = -2 * M_PI;
  run.has_end = true;
  run.end = {0.0123, -0.0456, 0.0};
  run.end_from = "ends.csv:2";
  report.runs.push_back(run);
  const std::string text = FormatImportReport(report);
  EXPECT_THAT(text,
              HasSubstr("wheels: /joint_states (sensor_msgs/msg/"
                        "JointState), 1200 messages"));
  EXPECT_THAT(text,
              HasSubstr("run-01\tcw\t3.00\t45.50\t426\t8.000\t-360.0\t0.0123\t"
                        "-0.0456\tends.csv:2\n"));
}

TEST(FormatBagInfo, ListsTopicsRolesAndTheTimeSpan) {
  BagInfo info;
  info.path = "session.mcap";
  info.format = "mcap";
  BagTopic wheels;
  wheels.topic = "/joint_states";
  wheels.type = "sensor_msgs/msg/JointState";
  wheels.messages = 100;
  wheels.first_ns = 1'000'000'000;
  wheels.last_ns = 11'000'000'000;
  wheels.roles = {"wheels (joint_state)"};
  // Header stamps 1.38 s ahead of the log times: the sender's clock.
  wheels.has_header = true;
  wheels.stamped_messages = 100;
  wheels.first_stamp_ns = 2'380'000'000;
  wheels.last_stamp_ns = 12'380'000'000;
  info.topics.push_back(wheels);
  BagTopic log;
  log.topic = "/rosout";
  log.type = "rcl_interfaces/msg/Log";
  info.topics.push_back(log);
  const std::string text = FormatBagInfo(info);
  EXPECT_THAT(text, HasSubstr("session.mcap: mcap, 2 topics"));
  EXPECT_THAT(text,
              HasSubstr("topic\ttype\tmessages\tfirst_s\tlast_s\t"
                        "stamp_first_s\tstamp_last_s\tcan serve as\n"));
  EXPECT_THAT(text,
              HasSubstr("/joint_states\tsensor_msgs/msg/JointState\t100\t1.000"
                        "\t11.000\t2.380\t12.380\twheels (joint_state)\n"));
  EXPECT_THAT(text,
              HasSubstr("/rosout\trcl_interfaces/msg/Log\t0\t0.000\t"
                        "0.000\t-\t-\t-\n"));
  EXPECT_THAT(text, HasSubstr("time span: 10.000 s (1.000 .. 11.000)"));
  EXPECT_THAT(text, HasSubstr("header stamps: 10.000 s (2.380 .. 12.380)"));
}

}  // namespace
}  // namespace odocal
