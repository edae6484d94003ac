#include "odocal/bag/ros1_reader.h"

#include <fstream>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

using ::testing::HasSubstr;

class Ros1Fixture : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& compression,
                              const std::string& options = "") {
    wheels_ = testing::MakeWheelSamples(40);
    poses_ = testing::MakePoseSamples(20);
    const std::filesystem::path path = dir_.path() / "fixture.bag";
    std::string log;
    EXPECT_TRUE(testing::WriteRos1Fixture(
        testing::MakeSpec(wheels_, poses_, /*ros2=*/false),
        path,
        compression,
        options,
        &log))
        << log;
    return path;
  }

  testing::ScratchDir dir_;
  std::vector<testing::WheelSample> wheels_;
  std::vector<testing::PoseSample> poses_;
};

TEST_F(Ros1Fixture, ReadsEveryValueFromUncompressedBz2AndLz4Chunks) {
  for (const std::string compression : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    // A small chunk threshold: the messages span many chunks.
    const auto path = Write(compression, "--chunk-threshold=2000");
    std::vector<testing::DecodedMessage> messages;
    std::string error;
    ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
    testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/false);
  }
}

TEST_F(Ros1Fixture, ListsConnectionsWithTheirStoredDefinitions) {
  const auto path = Write("lz4");
  std::string error;
  auto reader = Ros1Reader::Open(path, &error);
  ASSERT_NE(reader, nullptr) << error;
  ASSERT_EQ(reader->connections().size(), 3u);
  const Connection* vendor = nullptr;
  for (const Connection& c : reader->connections()) {
    if (c.topic == "/drivers") vendor = &c;
  }
  ASSERT_NE(vendor, nullptr);
  EXPECT_EQ(vendor->type, "acme_msgs/DriverStates");
  EXPECT_EQ(vendor->message_encoding, "ros1");
  EXPECT_EQ(vendor->schema_encoding, "ros1msg");
  EXPECT_THAT(vendor->schema, HasSubstr("MSG: acme_msgs/DriverState"));
  EXPECT_EQ(reader->format(), BagFormat::kRos1);
}

TEST_F(Ros1Fixture, RefusesATruncatedBag) {
  const auto path = Write("bz2");
  const std::string bytes = testing::ReadFileBytes(path);
  testing::WriteFileBytes(path, bytes.substr(0, bytes.size() * 2 / 3));
  std::string error;
  EXPECT_EQ(Ros1Reader::Open(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("truncated"));
  EXPECT_THAT(error, HasSubstr(path.string()));
}

// The chunk header's "size=" field is the uncompressed size (bag format
// 2.0): a 4-byte little-endian value after "size=".
size_t FirstChunkSize(const std::string& bytes) {
  const size_t op = bytes.find(std::string("op=\x05", 4));
  const size_t size = bytes.find("size=", op > 200 ? op - 200 : 0);
  return size == std::string::npos ? 0 : size + 5;
}

TEST_F(Ros1Fixture, RefusesADecompressionBombBeforeAllocating) {
  const auto path = Write("bz2");
  std::string bytes = testing::ReadFileBytes(path);
  const size_t size = FirstChunkSize(bytes);
  ASSERT_GT(size, 0u);
  bytes.replace(size, 4, std::string("\xFF\xFF\xFF\x7F", 4));
  testing::WriteFileBytes(path, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("decompression bomb"));
}

TEST_F(Ros1Fixture, RefusesAChunkThatExpandsBeyondItsDeclaredSize) {
  for (const std::string compression : {"bz2", "lz4"}) {
    SCOPED_TRACE(compression);
    const auto path = Write(compression);
    std::string bytes = testing::ReadFileBytes(path);
    const size_t size = FirstChunkSize(bytes);
    ASSERT_GT(size, 0u);
    bytes.replace(size, 4, std::string("\x10\x00\x00\x00", 4));  // 16 bytes.
    testing::WriteFileBytes(path, bytes);
    EXPECT_THAT(testing::ReadError(path), HasSubstr("more than the 16 bytes"));
  }
}

TEST_F(Ros1Fixture, RefusesCorruptCompressedData) {
  const auto path = Write("bz2");
  std::string bytes = testing::ReadFileBytes(path);
  const size_t bz = bytes.find("BZh");
  ASSERT_NE(bz, std::string::npos);
  for (size_t i = 10; i < 40; ++i) bytes[bz + i] ^= 0x55;
  testing::WriteFileBytes(path, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("chunk: bz2"));
}

TEST(Ros1Reader, RefusesAnotherBagVersion) {
  testing::ScratchDir dir;
  const auto path = dir.path() / "old.bag";
  testing::WriteFileBytes(path, "#ROSBAG V1.2\nxxxxxxxxxxxxxxxxxxx");
  std::string error;
  EXPECT_EQ(OpenBag(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("2.0"));
}

}  // namespace
}  // namespace odocal::bag
