#include "odocal/bag/sqlite_reader.h"

#include <fstream>
#include <string>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A rosbag2 sqlite3 fixture of 'schema' in 'dir', opened as one .db3 file.
std::unique_ptr<SqliteReader> OpenFixture(const testing::ScratchDir& dir,
                                          const std::string& schema) {
  std::string log;
  EXPECT_TRUE(testing::WriteRos2SqliteFixture(
      testing::MakeSpec(testing::MakeWheelSamples(3),
                        testing::MakePoseSamples(2),
                        /*ros2=*/true),
      dir.path() / "r",
      schema,
      "none",
      1,
      &log))
      << log;
  std::string error;
  auto reader = SqliteReader::Open(dir.path() / "r" / "r_0.db3",
                                   "r_0.db3",
                                   /*zstd_messages=*/false,
                                   &error);
  EXPECT_NE(reader, nullptr) << error;
  return reader;
}

TEST(SqliteReader, ListsTopicsWithDefinitionsFromTheMessageDefinitionsTable) {
  testing::ScratchDir dir;
  auto reader = OpenFixture(dir, "jazzy");
  ASSERT_NE(reader, nullptr);
  ASSERT_EQ(reader->connections().size(), 3u);
  const Connection& vendor = reader->connections()[2];
  EXPECT_EQ(vendor.topic, "/drivers");
  EXPECT_EQ(vendor.type, "acme_msgs/msg/DriverStates");
  EXPECT_EQ(vendor.message_encoding, "cdr");
  EXPECT_EQ(vendor.schema_encoding, "ros2msg");
  EXPECT_THAT(vendor.schema, HasSubstr("int64 measured_travel"));
  int count = 0;
  std::string error;
  ASSERT_TRUE(
      reader->ReadMessages([&](const Message&) { return ++count > 0; }, &error))
      << error;
  // 3 JointState, 3 vendor and 2 PoseStamped messages (testing::MakeSpec).
  EXPECT_EQ(count, 3 * 2 + 2);
}

TEST(SqliteReader, HumbleTopicsHaveNoDefinition) {
  testing::ScratchDir dir;
  auto reader = OpenFixture(dir, "humble");
  ASSERT_NE(reader, nullptr);
  for (const Connection& c : reader->connections()) {
    EXPECT_EQ(c.schema, "") << c.topic;
    EXPECT_EQ(c.schema_encoding, "") << c.topic;
  }
}

TEST(SqliteReader, RefusesAFileThatIsNotARosbag2Database) {
  testing::ScratchDir dir;
  const fs::path path = dir.path() / "x.db3";
  std::ofstream(path) << "SQLite format 3" << std::string(200, 'x');
  std::string error;
  EXPECT_EQ(SqliteReader::Open(path, "x.db3", false, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("x.db3: not a rosbag2 sqlite3 file"));
}

}  // namespace
}  // namespace odocal::bag
