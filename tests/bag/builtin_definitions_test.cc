#include "odocal/bag/builtin_definitions.h"

#include <string>

#include "gtest/gtest.h"
#include "odocal/bag/message_schema.h"

namespace odocal::bag {
namespace {

TEST(NormalizeTypeName, DropsTheMsgInfix) {
  EXPECT_EQ(NormalizeTypeName("sensor_msgs/msg/JointState"),
            "sensor_msgs/JointState");
  EXPECT_EQ(NormalizeTypeName("sensor_msgs/JointState"),
            "sensor_msgs/JointState");
}

// The field lists of the ROS 2 Jazzy definitions (ros2/common_interfaces),
// written out here by hand.
TEST(BuiltinDefinition, ParsesEveryBuiltInTypeWithTheRos2Fields) {
  struct Case {
    const char* type;
    std::vector<std::string> fields;
  };
  const Case cases[] = {
      {"sensor_msgs/msg/JointState",
       {"header", "name", "position", "velocity", "effort"}},
      {"nav_msgs/msg/Odometry", {"header", "child_frame_id", "pose", "twist"}},
      {"geometry_msgs/msg/PoseStamped", {"header", "pose"}},
      {"geometry_msgs/msg/TransformStamped",
       {"header", "child_frame_id", "transform"}},
      {"tf2_msgs/msg/TFMessage", {"transforms"}},
  };
  for (const Case& c : cases) {
    MessageSchema schema;
    std::string error;
    ASSERT_TRUE(ParseMessageSchema(c.type, "", Dialect::kRos2, &schema, &error))
        << error;
    std::vector<std::string> names;
    for (const FieldDef& f : schema.types[0].fields) names.push_back(f.name);
    EXPECT_EQ(names, c.fields) << c.type;
  }
  EXPECT_EQ(BuiltinDefinition("acme_msgs/msg/Unknown"), nullptr);
}

TEST(BuiltinDefinition, OdometryCarriesBothCovarianceMatrices) {
  MessageSchema schema;
  std::string error;
  ASSERT_TRUE(ParseMessageSchema(
      "nav_msgs/Odometry", "", Dialect::kRos2, &schema, &error));
  // header: stamp 8 + frame_id 4; child_frame_id 4; pose: 7 doubles + 36;
  // twist: 6 doubles + 36 (bytes on the wire without CDR padding).
  EXPECT_EQ(schema.types[0].min_bytes, 8u + 4u + 4u + 8u * 43u + 8u * 42u);
}

}  // namespace
}  // namespace odocal::bag
