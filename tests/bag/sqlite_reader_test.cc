#include "odocal/bag/sqlite_reader.h"

#include <fstream>
#include <string>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::odocal::testing::MakePoseSamples;
using ::odocal::testing::MakeSpec;
using ::odocal::testing::MakeWheelSamples;
using ::odocal::testing::ScratchDir;
using ::odocal::testing::WriteRos2SqliteFixture;
using ::testing::HasSubstr;

TEST(SqliteReader, ListsTopicsWithDefinitionsFromTheMessageDefinitionsTable) {
  ScratchDir dir;
  std::string log;
  ASSERT_TRUE(WriteRos2SqliteFixture(
      MakeSpec(MakeWheelSamples(3), MakePoseSamples(2), /*ros2=*/true),
      dir.path() / "r",
      "jazzy",
      "none",
      1,
      &log))
      << log;
  std::string error;
  auto reader = SqliteReader::Open(dir.path() / "r" / "r_0.db3",
                                   "r_0.db3",
                                   /*zstd_messages=*/false,
                                   &error);
  ASSERT_NE(reader, nullptr) << error;
  ASSERT_EQ(reader->connections().size(), 3u);
  const Connection& vendor = reader->connections()[2];
  EXPECT_EQ(vendor.topic, "/drivers");
  EXPECT_EQ(vendor.type, "acme_msgs/msg/DriverStates");
  EXPECT_EQ(vendor.message_encoding, "cdr");
  EXPECT_EQ(vendor.schema_encoding, "ros2msg");
  EXPECT_THAT(vendor.schema, HasSubstr("int64 measured_travel"));
  int count = 0;
  ASSERT_TRUE(
      reader->ReadMessages([&](const Message&) { return ++count > 0; }, &error))
      << error;
  EXPECT_EQ(count, 3 * 2 + 2);
}

TEST(SqliteReader, HumbleTopicsHaveNoDefinition) {
  ScratchDir dir;
  std::string log;
  ASSERT_TRUE(WriteRos2SqliteFixture(
      MakeSpec(MakeWheelSamples(3), MakePoseSamples(2), /*ros2=*/true),
      dir.path() / "r",
      "humble",
      "none",
      1,
      &log))
      << log;
  std::string error;
  auto reader = SqliteReader::Open(dir.path() / "r" / "r_0.db3",
                                   "r_0.db3",
                                   /*zstd_messages=*/false,
                                   &error);
  ASSERT_NE(reader, nullptr) << error;
  for (const Connection& c : reader->connections()) {
    EXPECT_EQ(c.schema, "") << c.topic;
    EXPECT_EQ(c.schema_encoding, "") << c.topic;
  }
}

TEST(SqliteReader, RefusesAFileThatIsNotARosbag2Database) {
  ScratchDir dir;
  const fs::path path = dir.path() / "x.db3";
  std::ofstream(path) << "SQLite format 3" << std::string(200, 'x');
  std::string error;
  EXPECT_EQ(SqliteReader::Open(path, "x.db3", false, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("x.db3: not a rosbag2 sqlite3 file"));
}

}  // namespace
}  // namespace odocal::bag
