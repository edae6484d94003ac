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

// Runs the SQL 'script' on the fixture's database with Python's sqlite3
// module (executescript: several statements).
void PatchFixture(const testing::ScratchDir& dir, const std::string& script) {
  const fs::path python = dir.path() / "patch.py";
  testing::WriteFileBytes(python,
                          "import sqlite3, sys\n"
                          "db = sqlite3.connect(sys.argv[1])\n"
                          "db.executescript(open(sys.argv[2]).read())\n"
                          "db.commit()\n");
  testing::WriteFileBytes(dir.path() / "patch.sql", script);
  std::string log;
  EXPECT_TRUE(testing::RunWriter(
      std::string(ODOCAL_PYTHON3) + " " + testing::Quote(python) + " " +
          testing::Quote(dir.path() / "r" / "r_0.db3") + " " +
          testing::Quote(dir.path() / "patch.sql"),
      dir.path() / "patch.log",
      &log))
      << log;
}

// A messages table whose data is a generated column: zeroblob(50 MB) per
// row, computed on every read (and for the sort by timestamp), from a file
// of a few KB. rosbag2 stores its columns; this is refused at open.
TEST(SqliteReader, RefusesAGeneratedDataColumn) {
  testing::ScratchDir dir;
  ASSERT_NE(OpenFixture(dir, "jazzy"), nullptr);
  PatchFixture(dir,
               "ALTER TABLE messages RENAME TO m0;\n"
               "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id "
               "INTEGER NOT NULL, timestamp INTEGER NOT NULL, n INTEGER, "
               "data BLOB GENERATED ALWAYS AS (zeroblob(n)) VIRTUAL);\n"
               "INSERT INTO messages(id, topic_id, timestamp, n) SELECT id, "
               "topic_id, timestamp, 50000000 FROM m0;\n"
               "DROP TABLE m0;\n");
  std::string error;
  EXPECT_EQ(SqliteReader::Open(dir.path() / "r" / "r_0.db3",
                               "r_0.db3",
                               /*zstd_messages=*/false,
                               &error),
            nullptr);
  EXPECT_THAT(error,
              HasSubstr("r_0.db3: column messages.data is generated: not a "
                        "rosbag2 sqlite3 file"));
}

// A negative timestamp is no receive time (before 1970): refused with the
// row, not printed as a negative time.
TEST(SqliteReader, RefusesANegativeLogTime) {
  testing::ScratchDir dir;
  ASSERT_NE(OpenFixture(dir, "jazzy"), nullptr);
  PatchFixture(dir, "UPDATE messages SET timestamp = -5;\n");
  std::string error;
  auto reader = SqliteReader::Open(
      dir.path() / "r" / "r_0.db3", "r_0.db3", false, &error);
  ASSERT_NE(reader, nullptr) << error;
  EXPECT_FALSE(
      reader->ReadMessages([](const Message&) { return true; }, &error));
  EXPECT_EQ(error,
            "r_0.db3: message 1: log time -5 ns is before 1970 (not a "
            "receive time)");
}

}  // namespace
}  // namespace odocal::bag
