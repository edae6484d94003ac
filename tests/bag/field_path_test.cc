#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/bag/message_decoder.h"

namespace odocal::bag {
namespace {

using ::testing::HasSubstr;

Value Number(double v) {
  Value value;
  value.number = v;
  return value;
}

Value Integer(int64_t v) {
  Value value = Number(static_cast<double>(v));
  value.integer = v;
  value.is_integer = true;
  return value;
}

Value Text(const std::string& text) {
  Value value;
  value.kind = Value::Kind::kString;
  value.text = text;
  return value;
}

Value Array(std::vector<Value> elements) {
  Value value;
  value.kind = Value::Kind::kArray;
  value.elements = std::move(elements);
  return value;
}

Value Struct(const std::string& type,
             std::vector<std::pair<std::string, Value>> fields) {
  Value value;
  value.kind = Value::Kind::kStruct;
  value.type = type;
  value.fields = std::move(fields);
  return value;
}

// A JointState as the decoder builds it.
Value JointState() {
  return Struct(
      "sensor_msgs/msg/JointState",
      {{"header",
        Struct(
            "std_msgs/Header",
            {{"stamp",
              Struct("builtin_interfaces/Time",
                     {{"sec", Integer(12)}, {"nanosec", Integer(500000000)}})},
             {"frame_id", Text("base")}})},
       {"name", Array({Text("left_wheel_joint"), Text("right_wheel_joint")})},
       {"position", Array({Number(1.5), Number(-2.5)})},
       {"velocity", Array({})},
       {"effort", Array({})}});
}

const Value* Resolve(const std::string& text, std::string* error) {
  static const Value root = JointState();
  FieldPath path;
  if (!FieldPath::Parse(text, &path, error)) return nullptr;
  EXPECT_EQ(path.text(), text);
  return path.Resolve(root, error);
}

TEST(FieldPath, SelectsByNameByIndexAndByNestedField) {
  std::string error;
  const Value* left = Resolve("position[left_wheel_joint]", &error);
  ASSERT_NE(left, nullptr) << error;
  EXPECT_EQ(left->number, 1.5);
  const Value* right = Resolve("position[1]", &error);
  ASSERT_NE(right, nullptr) << error;
  EXPECT_EQ(right->number, -2.5);
  const Value* frame = Resolve("header.frame_id", &error);
  ASSERT_NE(frame, nullptr) << error;
  EXPECT_EQ(frame->text, "base");
  const Value* stamp = Resolve("header.stamp", &error);
  ASSERT_NE(stamp, nullptr);
  double seconds = 0.0;
  ASSERT_TRUE(StampSeconds(*stamp, &seconds, &error)) << error;
  EXPECT_EQ(seconds, 12.5);
}

TEST(FieldPath, SaysWhichFieldsThereAreWhenOneIsMissing) {
  std::string error;
  EXPECT_EQ(Resolve("foo", &error), nullptr);
  EXPECT_EQ(error,
            "no field 'foo' in sensor_msgs/msg/JointState; fields: header, "
            "name, position, velocity, effort");
  EXPECT_EQ(Resolve("header.stamp.secs", &error), nullptr);
  EXPECT_EQ(error,
            "no field 'secs' in builtin_interfaces/Time; fields: sec, "
            "nanosec");
}

TEST(FieldPath, SaysWhichNamesThereAreWhenAKeyIsMissing) {
  std::string error;
  EXPECT_EQ(Resolve("position[caster]", &error), nullptr);
  EXPECT_EQ(error,
            "position[caster]: no 'caster' in name; names: "
            "left_wheel_joint, right_wheel_joint");
}

TEST(FieldPath, RefusesAnIndexOutOfRangeAndSubscriptsOfNonArrays) {
  std::string error;
  EXPECT_EQ(Resolve("position[2]", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("index 2 out of range: 'position' has 2"));
  EXPECT_EQ(Resolve("velocity[right_wheel_joint]", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("'velocity' has 0 elements"));
  EXPECT_EQ(Resolve("header[0]", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("'header' is not an array"));
  EXPECT_EQ(Resolve("header.frame_id.x", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("'header.frame_id' is not a message"));
}

TEST(FieldPath, RefusesMalformedPaths) {
  for (const char* text : {"", "a..b", "a[", "a[]", "a[0]b", "a-b", ".a"}) {
    FieldPath path;
    std::string error;
    EXPECT_FALSE(FieldPath::Parse(text, &path, &error)) << text;
    EXPECT_THAT(error, HasSubstr("field path '")) << text;
  }
}

TEST(StampSeconds, ReadsRos1StampsAndRefusesOtherValues) {
  const Value ros1 =
      Struct("time", {{"secs", Integer(3)}, {"nsecs", Integer(250000000)}});
  double seconds = 0.0;
  std::string error;
  ASSERT_TRUE(StampSeconds(ros1, &seconds, &error)) << error;
  EXPECT_EQ(seconds, 3.25);
  EXPECT_FALSE(StampSeconds(JointState(), &seconds, &error));
  EXPECT_THAT(error, HasSubstr("not a stamp"));
}

}  // namespace
}  // namespace odocal::bag
