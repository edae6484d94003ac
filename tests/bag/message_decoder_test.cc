#include "odocal/bag/message_decoder.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every primitive kind, fixed and variable arrays, and a float64 after a
// string and a uint8 (CDR pads it to 8 bytes; ROS 1 does not).
constexpr char kAllTypes[] =
    "bool flag\nint8 i8\nuint8 u8\nint16 i16\nuint16 u16\nint32 i32\n"
    "uint32 u32\nint64 i64\nuint64 u64\nfloat32 f32\nfloat64 f64\n"
    "string text\nfloat64[3] fixed\nint16[] seq\nstring[] words\n"
    "uint8 after_strings\nfloat64 aligned\n";

testing::json AllTypesSpec(bool ros2) {
  // JavaScript needs the 64-bit values as strings; Python takes integers.
  const testing::json i64 = ros2 ? testing::json("-9007199254740993")
                                 : testing::json(-9007199254740993);
  const testing::json u64 = ros2 ? testing::json("18446744073709551615")
                                 : testing::json(18446744073709551615u);
  testing::json value = {
      {"flag", true},
      {"i8", -7},
      {"u8", 250},
      {"i16", -30000},
      {"u16", 60000},
      {"i32", -2000000000},
      {"u32", 4000000000u},
      {"i64", i64},
      {"u64", u64},
      {"f32", 1.5},
      {"f64", -2.25e-300},
      // ASCII: @foxglove/cdr 3 writes the UTF-16 length of a
      // string as its byte length, wrong for other characters.
      {"text", "hello, odocal"},
      {"fixed", {1.0, 2.0, 3.0}},
      {"seq", {-1, 2, -3}},
      {"words", {"a", "bc", ""}},
      {"after_strings", 9},
      {"aligned", 0.1}};
  return {{"topics",
           {{{"topic", "/all"},
             {"type", "acme_msgs/AllTypes"},
             {"definition", kAllTypes}}}},
          {"messages",
           {{{"topic", "/all"}, {"log_time_ns", "5"}, {"value", value}}}}};
}

void ExpectAllTypes(const Value& v) {
  auto integer = [&](const char* name) { return v.Field(name)->integer; };
  auto number = [&](const char* name) { return v.Field(name)->number; };
  EXPECT_EQ(integer("flag"), 1);
  EXPECT_EQ(integer("i8"), -7);
  EXPECT_EQ(integer("u8"), 250);
  EXPECT_EQ(integer("i16"), -30000);
  EXPECT_EQ(integer("u16"), 60000);
  EXPECT_EQ(integer("i32"), -2000000000);
  EXPECT_EQ(integer("u32"), 4000000000);
  EXPECT_EQ(integer("i64"), -9007199254740993);
  EXPECT_EQ(number("u64"), 18446744073709551615.0);
  EXPECT_FALSE(v.Field("f32")->is_integer);
  EXPECT_EQ(number("f32"), 1.5);
  EXPECT_EQ(number("f64"), -2.25e-300);
  EXPECT_EQ(v.Field("text")->text, "hello, odocal");
  ASSERT_EQ(v.Field("fixed")->elements.size(), 3u);
  EXPECT_EQ(v.Field("fixed")->elements[2].number, 3.0);
  ASSERT_EQ(v.Field("seq")->elements.size(), 3u);
  EXPECT_EQ(v.Field("seq")->elements[2].integer, -3);
  ASSERT_EQ(v.Field("words")->elements.size(), 3u);
  EXPECT_EQ(v.Field("words")->elements[1].text, "bc");
  EXPECT_EQ(v.Field("words")->elements[2].text, "");
  EXPECT_EQ(integer("after_strings"), 9);
  EXPECT_EQ(number("aligned"), 0.1);
}

TEST(MessageDecoder, DecodesEveryPrimitiveAsTheCdrWriterSerializedIt) {
  testing::ScratchDir dir;
  std::string log;
  ASSERT_TRUE(testing::WriteMcapFixture(
      AllTypesSpec(true), dir.path() / "all.mcap", "--compression=zstd", &log))
      << log;
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(
      testing::ReadAndDecode(dir.path() / "all.mcap", &messages, &error))
      << error;
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].value.type, "acme_msgs/msg/AllTypes");
  ExpectAllTypes(messages[0].value);
}

TEST(MessageDecoder, DecodesEveryPrimitiveAsRosbagSerializedIt) {
  testing::ScratchDir dir;
  std::string log;
  ASSERT_TRUE(testing::WriteRos1Fixture(
      AllTypesSpec(false), dir.path() / "all.bag", "none", "", &log))
      << log;
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(dir.path() / "all.bag", &messages, &error))
      << error;
  ASSERT_EQ(messages.size(), 1u);
  ExpectAllTypes(messages[0].value);
}

// The first /joint_states message of a fixture, its connection and bytes.
struct Payload {
  Connection connection;
  std::vector<uint8_t> bytes;
};

Payload FirstJointState(const fs::path& path) {
  Payload payload;
  std::string error;
  auto reader = OpenBag(path, &error);
  EXPECT_NE(reader, nullptr) << error;
  if (reader == nullptr) return payload;
  for (const Connection& c : reader->connections()) {
    if (c.topic == "/joint_states") payload.connection = c;
  }
  reader->ReadMessages(
      [&](const Message& m) {
        if (m.connection_id != payload.connection.id) return true;
        payload.bytes.assign(m.data, m.data + m.size);
        return false;
      },
      &error);
  return payload;
}

class ShortAndLongMessages : public ::testing::TestWithParam<std::string> {};

TEST_P(ShortAndLongMessages, AreRefusedNamingTheField) {
  testing::ScratchDir dir;
  std::string log;
  const testing::json spec = testing::MakeSpec(testing::MakeWheelSamples(2),
                                               testing::MakePoseSamples(1),
                                               /*ros2=*/GetParam() == "mcap",
                                               false);
  const fs::path path = dir.path() / ("fixture." + GetParam());
  ASSERT_TRUE(GetParam() == "mcap"
                  ? testing::WriteMcapFixture(spec, path, "", &log)
                  : testing::WriteRos1Fixture(spec, path, "none", "", &log))
      << log;
  Payload payload = FirstJointState(path);
  ASSERT_FALSE(payload.bytes.empty());
  std::unique_ptr<MessageDecoder> decoder;
  std::string error;
  ASSERT_TRUE(MessageDecoder::Create(payload.connection, &decoder, &error))
      << error;
  Value value;
  ASSERT_TRUE(decoder->Decode(
      payload.bytes.data(), payload.bytes.size(), &value, &error))
      << error;
  // The last 12 bytes hold effort's and velocity's empty lengths and the
  // end of position: cut there, position's two float64 (16 bytes) no
  // longer fit in the bytes left, which the decoder sees from the count.
  EXPECT_FALSE(decoder->Decode(
      payload.bytes.data(), payload.bytes.size() - 12, &value, &error));
  EXPECT_THAT(error,
              HasSubstr("field 'position': 2 elements, more than the rest"));
  EXPECT_THAT(error, HasSubstr("JointState"));
  std::vector<uint8_t> longer = payload.bytes;
  longer.resize(longer.size() + 8, 0);
  EXPECT_FALSE(decoder->Decode(longer.data(), longer.size(), &value, &error));
  EXPECT_THAT(error, HasSubstr("8 bytes after its last field"));
  EXPECT_FALSE(decoder->Decode(payload.bytes.data(), 2, &value, &error));
}

INSTANTIATE_TEST_SUITE_P(McapAndRos1,
                         ShortAndLongMessages,
                         ::testing::Values("mcap", "bag"));

// The first JointState payload of a one-sample MCAP fixture, and its
// decoder.
struct JointStateCase {
  testing::ScratchDir dir;
  Payload payload;
  std::unique_ptr<MessageDecoder> decoder;
};

void MakeJointStateCase(JointStateCase* c) {
  std::string log;
  const fs::path path = c->dir.path() / "f.mcap";
  ASSERT_TRUE(testing::WriteMcapFixture(
      testing::MakeSpec(testing::MakeWheelSamples(1), {}, true, false),
      path,
      "",
      &log))
      << log;
  c->payload = FirstJointState(path);
  ASSERT_FALSE(c->payload.bytes.empty());
  std::string error;
  ASSERT_TRUE(
      MessageDecoder::Create(c->payload.connection, &c->decoder, &error))
      << error;
}

TEST(MessageDecoder, RefusesAnArrayLengthBeyondTheMessage) {
  JointStateCase c;
  ASSERT_NO_FATAL_FAILURE(MakeJointStateCase(&c));
  // CDR: header (4), stamp (8), frame_id "base_link" (4 + 10, padded to 16):
  // the 'name' count follows at byte 4 + 8 + 16 = 28.
  std::vector<uint8_t> bytes = c.payload.bytes;
  ASSERT_EQ(bytes[28], 2);
  bytes[28] = 0xFF;
  bytes[31] = 0x7F;
  Value value;
  std::string error;
  EXPECT_FALSE(c.decoder->Decode(bytes.data(), bytes.size(), &value, &error));
  EXPECT_THAT(error, HasSubstr("more than the rest of the message can hold"));
}

// A decoder for 'definition' (ros1msg when 'ros1', else ros2msg).
std::unique_ptr<MessageDecoder> DecoderFor(const std::string& definition,
                                           bool ros1) {
  Connection connection;
  connection.topic = "/big";
  connection.type = "acme_msgs/Big";
  connection.message_encoding = ros1 ? "ros1" : "cdr";
  connection.schema_encoding = ros1 ? "ros1msg" : "ros2msg";
  connection.schema = definition;
  std::unique_ptr<MessageDecoder> decoder;
  std::string error;
  EXPECT_TRUE(MessageDecoder::Create(connection, &decoder, &error)) << error;
  return decoder;
}

// A message of one sequence, written here from the wire format (CDR: the
// 4-byte encapsulation header 0,1 (little endian) and two option bytes, then
// the u32 count; ROS 1: the u32 count), with 'count' elements of
// 'element_bytes' zero bytes each.
std::vector<uint8_t> SequenceMessage(bool ros1,
                                     uint32_t count,
                                     size_t element_bytes) {
  std::vector<uint8_t> bytes;
  if (!ros1) bytes = {0, 1, 0, 0};
  for (int i = 0; i < 4; ++i) bytes.push_back((count >> (8 * i)) & 0xFF);
  bytes.resize(bytes.size() + count * element_bytes, 0);
  return bytes;
}

// The peak resident memory (bytes) a child process reaches decoding
// 'bytes': the decode runs in a fork so that its peak is its own.
int64_t PeakBytesOfDecode(const MessageDecoder& decoder,
                          const std::vector<uint8_t>& bytes,
                          std::string* error) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    close(pipe_fds[0]);
    Value value;
    std::string what;
    decoder.Decode(bytes.data(), bytes.size(), &value, &what);
    const ssize_t ignored = write(pipe_fds[1], what.data(), what.size());
    (void)ignored;
    _exit(0);
  }
  close(pipe_fds[1]);
  char buffer[512];
  ssize_t got = 0;
  while ((got = read(pipe_fds[0], buffer, sizeof(buffer))) > 0) {
    error->append(buffer, static_cast<size_t>(got));
  }
  close(pipe_fds[0]);
  int status = 0;
  struct rusage usage {};
  if (wait4(child, &status, 0, &usage) != child) return -1;
  return int64_t{usage.ru_maxrss} * 1024;  // ru_maxrss is in KiB.
}

// A uint8[] of 3 million elements in a 3 MB message (an MCAP chunk
// compresses such zeros 1000:1, so a 25 KB bag can hold it): fewer bytes
// than the message holds, but each element would become a Value of
// sizeof(Value) bytes: 3e6 * sizeof(Value) is about 400 MB. The count is
// refused before the array is sized, so the child's peak stays near the
// parent's plus the message.
TEST(MessageDecoder, RefusesAnArrayOfMoreValuesThanTheBudgetBeforeSizingIt) {
  constexpr uint32_t kCount = 3000000;
  for (const bool ros1 : {false, true}) {
    const std::unique_ptr<MessageDecoder> decoder =
        DecoderFor("uint8[] data\n", ros1);
    ASSERT_NE(decoder, nullptr);
    const std::vector<uint8_t> bytes = SequenceMessage(ros1, kCount, 1);
    struct rusage self {};
    getrusage(RUSAGE_SELF, &self);
    const int64_t parent_bytes = int64_t{self.ru_maxrss} * 1024;
    std::string error;
    const int64_t peak_bytes = PeakBytesOfDecode(*decoder, bytes, &error);
    EXPECT_THAT(error, HasSubstr("more than 1048576 values in one message"));
    // Sizing the array would take kCount * sizeof(Value) (about 400 MB);
    // a third of that admits the allocator's and the sanitizer's overhead
    // and the copy of the message, and still fails when the array is sized.
    const int64_t kAllowedBytes = kCount * int64_t{sizeof(Value)} / 3;
    EXPECT_LT(peak_bytes - parent_bytes, kAllowedBytes)
        << (ros1 ? "ros1" : "cdr");
  }
}

// An array's count is bounded by the bytes left divided by the bytes one
// element takes: a float64[] declaring 1000 elements in 4000 bytes (room for
// 500) is refused before anything is allocated.
TEST(MessageDecoder, BoundsAnArrayByTheWireSizeOfItsElements) {
  for (const bool ros1 : {false, true}) {
    const std::unique_ptr<MessageDecoder> decoder =
        DecoderFor("float64[] data\n", ros1);
    ASSERT_NE(decoder, nullptr);
    std::vector<uint8_t> bytes = SequenceMessage(ros1, 500, 8);
    bytes[ros1 ? 0 : 4] = 0xE8;  // 1000 = 0x3E8, little endian.
    bytes[ros1 ? 1 : 5] = 0x03;
    Value value;
    std::string error;
    EXPECT_FALSE(decoder->Decode(bytes.data(), bytes.size(), &value, &error));
    EXPECT_THAT(error,
                HasSubstr("1000 elements, more than the rest of the message"));
  }
}

// Fixed arrays nested 3 deep, 2^24 elements each: the fewest bytes of L3
// would be 2^72, which wraps a 64-bit count to 0 and would let an array of a
// million L3 pass as an array of empty messages (and be sized before its
// first element fails). It saturates instead, so the outer array is refused
// by the bytes left.
TEST(MessageDecoder, RefusesNestedFixedArraysWhoseSizeOverflows) {
  const std::string separator =
      "================================================\n";
  const std::string definition =
      "L3[1000000] x\n" + separator + "MSG: acme_msgs/L3\nL2[16777216] x\n" +
      separator + "MSG: acme_msgs/L2\nL1[16777216] x\n" + separator +
      "MSG: acme_msgs/L1\nuint8[16777216] v\n";
  for (const bool ros1 : {false, true}) {
    const std::unique_ptr<MessageDecoder> decoder =
        DecoderFor(definition, ros1);
    ASSERT_NE(decoder, nullptr);
    std::vector<uint8_t> bytes = SequenceMessage(ros1, 0, 0);
    Value value;
    std::string error;
    EXPECT_FALSE(decoder->Decode(bytes.data(), bytes.size(), &value, &error));
    EXPECT_THAT(error,
                HasSubstr("field 'x': 1000000 elements, more than the rest"));
  }
}

TEST(MessageDecoder, RefusesXcdr2Encapsulation) {
  JointStateCase c;
  ASSERT_NO_FATAL_FAILURE(MakeJointStateCase(&c));
  std::vector<uint8_t> bytes = c.payload.bytes;
  bytes[1] = 0x07;  // DELIMITED_CDR2 little endian.
  Value value;
  std::string error;
  EXPECT_FALSE(c.decoder->Decode(bytes.data(), bytes.size(), &value, &error));
  EXPECT_THAT(error, HasSubstr("CDR encapsulation 0,7"));
}

// Writes a jazzy rosbag2 sqlite3 fixture into 'dir' / "r", runs the SQL
// 'statement' on its database with Python's sqlite3 module, and returns
// the one-line error of reading it.
std::string ErrorAfterPatchingDb3(const testing::ScratchDir& dir,
                                  const std::string& statement) {
  std::string log;
  const fs::path path = dir.path() / "r";
  EXPECT_TRUE(testing::WriteRos2SqliteFixture(
      testing::MakeSpec(testing::MakeWheelSamples(2),
                        testing::MakePoseSamples(1),
                        /*ros2=*/true),
      path,
      "jazzy",
      "none",
      1,
      &log))
      << log;
  const fs::path script = dir.path() / "patch.py";
  testing::WriteFileBytes(script,
                          "import sqlite3, sys\n"
                          "db = sqlite3.connect(sys.argv[1])\n"
                          "db.execute(sys.argv[2])\n"
                          "db.commit()\n");
  EXPECT_TRUE(testing::RunWriter(
      std::string(ODOCAL_PYTHON3) + " " + testing::Quote(script) + " " +
          testing::Quote(path / "r_0.db3") + " \"" + statement + "\"",
      dir.path() / "patch.log",
      &log))
      << log;
  return testing::ReadError(path);
}

TEST(MessageDecoder, RefusesAStoredDefinitionThatDoesNotParse) {
  testing::ScratchDir dir;
  // Breaks line 10 of the vendor definition ("uint16 encoder_raw").
  EXPECT_EQ(ErrorAfterPatchingDb3(
                dir,
                "UPDATE message_definitions SET encoded_message_definition="
                "replace(encoded_message_definition, 'uint16 encoder_raw', "
                "'uint16[ encoder_raw')"),
            "definition of acme_msgs/DriverState: line 10: bad array type "
            "'uint16['");
}

TEST(MessageDecoder, RefusesARecordedMessageShorterThanItsDefinition) {
  testing::ScratchDir dir;
  // 30 bytes: the CDR header and 26 bytes of payload.
  EXPECT_THAT(ErrorAfterPatchingDb3(
                  dir, "UPDATE messages SET data=substr(data, 1, 30)"),
              HasSubstr("message of 26 bytes: field '"));
}

TEST(MessageDecoder, RefusesAnUnknownMessageEncoding) {
  Connection connection;
  connection.topic = "/x";
  connection.type = "std_msgs/String";
  connection.message_encoding = "protobuf";
  std::unique_ptr<MessageDecoder> decoder;
  std::string error;
  EXPECT_FALSE(MessageDecoder::Create(connection, &decoder, &error));
  EXPECT_THAT(error, HasSubstr("message encoding 'protobuf'"));
}

}  // namespace
}  // namespace odocal::bag
