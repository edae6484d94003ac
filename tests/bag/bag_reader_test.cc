#include "odocal/bag/bag_reader.h"

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(BagFormatName, NamesEachFormat) {
  EXPECT_STREQ(BagFormatName(BagFormat::kMcap), "mcap");
  EXPECT_STREQ(BagFormatName(BagFormat::kRos2Sqlite), "ros2-sqlite3");
  EXPECT_STREQ(BagFormatName(BagFormat::kRos1), "ros1");
}

// Writes the same recording in every format and checks that OpenBag tells
// them apart and that SummarizeBag counts what the writers were given.
TEST(OpenBag, DetectsEachFormatAndSummarizesItsTopics) {
  testing::ScratchDir dir;
  const auto wheels = testing::MakeWheelSamples(12);
  const auto poses = testing::MakePoseSamples(5);
  std::string log;
  ASSERT_TRUE(testing::WriteMcapFixture(
      testing::MakeSpec(wheels, poses, true), dir.path() / "a.mcap", "", &log))
      << log;
  ASSERT_TRUE(
      testing::WriteRos2SqliteFixture(testing::MakeSpec(wheels, poses, true),
                                      dir.path() / "b",
                                      "jazzy",
                                      "none",
                                      1,
                                      &log))
      << log;
  ASSERT_TRUE(testing::WriteRos1Fixture(testing::MakeSpec(wheels, poses, false),
                                        dir.path() / "c.bag",
                                        "lz4",
                                        "",
                                        &log))
      << log;
  const std::pair<fs::path, BagFormat> cases[] = {
      {dir.path() / "a.mcap", BagFormat::kMcap},
      {dir.path() / "b", BagFormat::kRos2Sqlite},
      {dir.path() / "b" / "b_0.db3", BagFormat::kRos2Sqlite},
      {dir.path() / "c.bag", BagFormat::kRos1}};
  for (const auto& [path, format] : cases) {
    SCOPED_TRACE(path.string());
    std::string error;
    auto reader = OpenBag(path, &error);
    ASSERT_NE(reader, nullptr) << error;
    EXPECT_EQ(reader->format(), format);
    std::vector<TopicSummary> summary;
    ASSERT_TRUE(SummarizeBag(reader.get(), &summary, &error)) << error;
    std::map<std::string, TopicSummary> by_topic;
    for (const TopicSummary& s : summary) {
      for (const Connection& c : reader->connections()) {
        if (c.id == s.connection_id) by_topic[c.topic] = s;
      }
    }
    ASSERT_EQ(by_topic.size(), 3u);
    EXPECT_EQ(by_topic["/joint_states"].count, 12);
    EXPECT_EQ(by_topic["/drivers"].count, 12);
    EXPECT_EQ(by_topic["/mocap/pose"].count, 5);
    // testing::MakeSpec logs /joint_states 500 ns after each sample's stamp.
    EXPECT_EQ(by_topic["/joint_states"].first_ns, wheels.front().t_ns + 500);
    EXPECT_EQ(by_topic["/joint_states"].last_ns, wheels.back().t_ns + 500);
    EXPECT_EQ(by_topic["/mocap/pose"].last_ns, poses.back().t_ns + 900);
  }
}

TEST(OpenBag, RefusesWhatIsNotABag) {
  testing::ScratchDir dir;
  const fs::path text = dir.path() / "notes.txt";
  std::ofstream(text) << "t_s,left_ticks,right_ticks\n";
  std::string error;
  EXPECT_EQ(OpenBag(text, &error), nullptr);
  EXPECT_EQ(error,
            text.string() +
                ": not a bag (neither MCAP, rosbag2 sqlite3, nor ROS 1 "
                "bag 2.0)");
  EXPECT_EQ(OpenBag(dir.path() / "missing.mcap", &error), nullptr);
  EXPECT_THAT(error, HasSubstr("missing.mcap: cannot open"));
  const fs::path empty = dir.path() / "empty.bag";
  std::ofstream(empty).close();
  EXPECT_EQ(OpenBag(empty, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("not a bag"));
  const fs::path zstd = dir.path() / "x.db3.zstd";
  std::ofstream(zstd) << "\x28\xB5\x2F\xFD" << std::string(20, '\0');
  EXPECT_EQ(OpenBag(zstd, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("open the rosbag2 directory"));
}

}  // namespace
}  // namespace odocal::bag
