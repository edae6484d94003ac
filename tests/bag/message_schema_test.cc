#include "odocal/bag/message_schema.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

using ::testing::HasSubstr;

const FieldDef* FindField(const MessageSchema& schema,
                          int type,
                          const std::string& name) {
  for (const FieldDef& field : schema.types[type].fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

TEST(ParseMessageSchema, SkipsCommentsConstantsAndRos2DefaultValues) {
  MessageSchema schema;
  std::string error;
  ASSERT_TRUE(ParseMessageSchema("acme_msgs/msg/Cfg",
                                 "# A comment line\n"
                                 "int32 MODE_A=1  # a constant\n"
                                 "string NAME=\"x # not a comment\"\n"
                                 "float64 gain 1.5   # a ROS 2 default value\n"
                                 "int32[] ids [1, 2]\n"
                                 "string<=8 label\n"
                                 "int16[<=4] bounded\n"
                                 "float64[9] matrix\n"
                                 "byte b\n"
                                 "char c\n",
                                 Dialect::kRos2,
                                 &schema,
                                 &error))
      << error;
  ASSERT_EQ(schema.types[0].fields.size(), 7u);
  EXPECT_EQ(schema.types[0].name, "acme_msgs/msg/Cfg");
  EXPECT_EQ(FindField(schema, 0, "gain")->primitive, Primitive::kFloat64);
  EXPECT_TRUE(FindField(schema, 0, "ids")->is_array);
  EXPECT_EQ(FindField(schema, 0, "ids")->fixed_length, 0u);
  EXPECT_EQ(FindField(schema, 0, "label")->primitive, Primitive::kString);
  EXPECT_FALSE(FindField(schema, 0, "label")->is_array);
  EXPECT_EQ(FindField(schema, 0, "bounded")->fixed_length, 0u);
  EXPECT_EQ(FindField(schema, 0, "matrix")->fixed_length, 9u);
  // ROS 2's byte is an unsigned octet.
  EXPECT_EQ(FindField(schema, 0, "b")->primitive, Primitive::kUint8);
  EXPECT_EQ(FindField(schema, 0, "c")->primitive, Primitive::kUint8);
}

TEST(ParseMessageSchema, ResolvesRos1HeaderTimeAndPackageRelativeNames) {
  MessageSchema schema;
  std::string error;
  ASSERT_TRUE(ParseMessageSchema(
      "acme_msgs/Wheels",
      "Header header\nWheel[2] wheels\nduration dt\nbyte legacy\n"
      "================================================================\n"
      "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
      "================================================================\n"
      "MSG: acme_msgs/Wheel\nint32 ticks\n",
      Dialect::kRos1,
      &schema,
      &error))
      << error;
  const FieldDef* header = FindField(schema, 0, "header");
  ASSERT_NE(header, nullptr);
  EXPECT_EQ(schema.types[header->type].name, "std_msgs/Header");
  const FieldDef* stamp = FindField(schema, header->type, "stamp");
  ASSERT_NE(stamp, nullptr);
  EXPECT_EQ(schema.types[stamp->type].fields[0].name, "secs");
  EXPECT_EQ(schema.types[stamp->type].fields[0].primitive, Primitive::kUint32);
  const FieldDef* dt = FindField(schema, 0, "dt");
  EXPECT_EQ(schema.types[dt->type].fields[0].primitive, Primitive::kInt32);
  const FieldDef* wheels = FindField(schema, 0, "wheels");
  EXPECT_EQ(schema.types[wheels->type].name, "acme_msgs/Wheel");
  EXPECT_EQ(wheels->fixed_length, 2u);
  // ROS 1's byte is the deprecated signed int8.
  EXPECT_EQ(FindField(schema, 0, "legacy")->primitive, Primitive::kInt8);
  // seq (4) + stamp (8) + frame_id length (4); 2 wheels of 4; dt 8; 1.
  EXPECT_EQ(schema.types[0].min_bytes, 16u + 8u + 8u + 1u);
}

TEST(ParseMessageSchema, FallsBackToBuiltInDefinitionsOfDependencies) {
  MessageSchema schema;
  std::string error;
  ASSERT_TRUE(ParseMessageSchema("acme_msgs/msg/Stamped",
                                 "std_msgs/Header header\nint64 ticks\n",
                                 Dialect::kRos2,
                                 &schema,
                                 &error))
      << error;
  const FieldDef* header = FindField(schema, 0, "header");
  const FieldDef* stamp = FindField(schema, header->type, "stamp");
  EXPECT_EQ(schema.types[stamp->type].name, "builtin_interfaces/Time");
  EXPECT_EQ(schema.types[stamp->type].fields[1].name, "nanosec");
}

TEST(ParseMessageSchema, NamesTheTypeAndLineOfWhatDoesNotParse) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"int32 a\nfloat64[ b\n",
       "definition of acme_msgs/T: line 2: bad array type 'float64['"},
      {"int32\n",
       "definition of acme_msgs/T: line 1: 'int32' has a type but "
       "no field name"},
      {"int32 2bad\n",
       "definition of acme_msgs/T: line 1: bad field name "
       "'2bad'"},
      {"Missing m\n",
       "definition of acme_msgs/T: line 1: type 'Missing' is "
       "not defined in the file (and not built in)"},
      {"int32[0] z\n",
       "definition of acme_msgs/T: line 1: bad array size "
       "in 'int32[0]'"},
      {"wstring w\n",
       "definition of acme_msgs/T: line 1: wstring is not "
       "supported"},
      {"int32 a\n=====\nint32 b\n",
       "definition of acme_msgs/T: line 3: "
       "expected 'MSG: <type>' after '==='"},
      {"int32 a\nU u\n=====\nMSG: acme_msgs/U\nint32 ok\nfloat64[x] bad\n",
       "definition of acme_msgs/U: line 6: bad array size in 'float64[x]'"},
  };
  for (const Case& c : cases) {
    MessageSchema schema;
    std::string error;
    EXPECT_FALSE(ParseMessageSchema(
        "acme_msgs/T", c.text, Dialect::kRos2, &schema, &error))
        << c.text;
    EXPECT_EQ(error, c.message);
  }
}

TEST(ParseMessageSchema, RefusesARecursiveDefinition) {
  MessageSchema schema;
  std::string error;
  EXPECT_FALSE(ParseMessageSchema(
      "acme_msgs/Node", "Node[] children\n", Dialect::kRos1, &schema, &error));
  EXPECT_THAT(error, HasSubstr("contains itself"));
}

TEST(ParseMessageSchema, RefusesAnUnknownTypeWithoutDefinition) {
  MessageSchema schema;
  std::string error;
  EXPECT_FALSE(ParseMessageSchema(
      "acme_msgs/msg/X", "", Dialect::kRos2, &schema, &error));
  EXPECT_EQ(error,
            "no definition of acme_msgs/msg/X in the file, and odocal has "
            "none built in");
}

}  // namespace
}  // namespace odocal::bag
