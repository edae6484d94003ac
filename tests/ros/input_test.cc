// The input detector and loader (odocal/input.h) on files whose first bytes
// are written here by hand from the formats' specifications (MCAP "\x89MCAP0",
// SQLite "SQLite format 3\0", ROS 1 "#ROSBAG V2.0", a zstd frame
// 28 B5 2F FD): what each path holds and the one line a path that does not
// load gets.
#include "odocal/input.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

TEST(DetectInputFormat, TellsEachFormatByItsContentsNotItsName) {
  const std::string dir = ::odocal::testing::MakeTempDir("input_detect");
  // Names that lie: each file's extension is another format's.
  std::ofstream(dir + "/a.bag", std::ios::binary) << "\x89MCAP0\r\n....";
  std::ofstream(dir + "/b.mcap", std::ios::binary)
      << std::string("SQLite format 3\0", 16) << "....";
  std::ofstream(dir + "/c.db3", std::ios::binary) << "#ROSBAG V2.0\n....";
  std::ofstream(dir + "/d.mcap") << "t_s,left_ticks,right_ticks\n";
  std::string problem = "stale";
  EXPECT_EQ(DetectInputFormat(dir + "/a.bag", &problem), InputFormat::kMcap);
  EXPECT_EQ(problem, "");
  EXPECT_EQ(DetectInputFormat(dir + "/b.mcap", nullptr), InputFormat::kSqlite3);
  EXPECT_EQ(DetectInputFormat(dir + "/c.db3", nullptr), InputFormat::kRos1Bag);
  EXPECT_EQ(DetectInputFormat(dir + "/d.mcap", nullptr), InputFormat::kNone);
  EXPECT_EQ(DetectInputFormat(dir + "/missing", nullptr), InputFormat::kNone);

  const std::string optiodom = ::odocal::testing::MakeTempDir("input_oo");
  std::ofstream(optiodom + "/123_metadata.csv") << "ngear,encRes\n";
  EXPECT_EQ(DetectInputFormat(optiodom, nullptr), InputFormat::kOptiOdom);
  EXPECT_EQ(DetectInputFormat(optiodom + "/123_metadata.csv", nullptr),
            InputFormat::kOptiOdom);
  std::ofstream(dir + "/metadata.yaml") << "rosbag2_bagfile_information:\n";
  EXPECT_EQ(DetectInputFormat(dir, nullptr), InputFormat::kRosbag2);
  std::ofstream(dir + "/dataset.yaml") << "format: odocal/1\n";
  EXPECT_EQ(DetectInputFormat(dir, nullptr), InputFormat::kDataset);
  EXPECT_EQ(DetectInputFormat(dir + "/dataset.yaml", nullptr),
            InputFormat::kDataset);
  EXPECT_TRUE(IsBagFormat(InputFormat::kRosbag2));
  EXPECT_FALSE(IsBagFormat(InputFormat::kOptiOdom));
  EXPECT_STREQ(InputFormatName(InputFormat::kRos1Bag), "ros1");
}

TEST(LoadInput, AnOldRosBagGetsItsVersionNotNoDataset) {
  // A ROS 1 bag of format 1.2 (its first line, "#ROSBAG V1.2"): the same
  // reason with and without a config, as bag-info gives it.
  const std::string dir = ::odocal::testing::MakeTempDir("input_v12");
  const std::string bag = dir + "/old";
  std::ofstream(bag, std::ios::binary) << "#ROSBAG V1.2\n\x01\x02\x03";
  std::string problem;
  EXPECT_EQ(DetectInputFormat(bag, &problem), InputFormat::kRos1Bag);
  EXPECT_EQ(problem,
            bag +
                ": a ROS 1 bag of a version other than 2.0 (only bag "
                "format 2.0 is supported)");
  EXPECT_TRUE(IsBagPath(bag));
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadInput(bag, InputOptions(), &dataset, nullptr, &error));
  EXPECT_EQ(error, problem);
  ImportConfig config;
  InputOptions with_config;
  with_config.config = &config;
  EXPECT_FALSE(LoadInput(bag, with_config, &dataset, nullptr, &error));
  EXPECT_EQ(error, problem);
  // A zstd-compressed file of a rosbag2 directory says so.
  std::ofstream(dir + "/x.db3.zstd", std::ios::binary) << "\x28\xB5\x2F\xFD..";
  EXPECT_FALSE(LoadInput(
      dir + "/x.db3.zstd", InputOptions(), &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("zstd-compressed"));
  EXPECT_FALSE(IsBagPath(dir + "/x.db3.zstd"));
}

TEST(LoadInput, ABagNeedsAConfigAndAConfigNeedsABag) {
  const std::string dir = ::odocal::testing::MakeTempDir("input_config");
  std::ofstream(dir + "/s.mcap", std::ios::binary) << "\x89MCAP0\r\n....";
  Dataset dataset;
  std::string error;
  InputOptions options;
  options.config_hint = "pass config=FILE";
  EXPECT_FALSE(LoadInput(dir + "/s.mcap", options, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("s.mcap: a ROS bag; pass config=FILE"));
  ImportConfig config;
  config.path = dir + "/import.yaml";
  options.config = &config;
  EXPECT_FALSE(LoadInput(dir, options, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("--config applies to bags only"));
  // The config's own path stands for its bags: none listed.
  EXPECT_FALSE(LoadInput(config.path, options, &dataset, nullptr, &error));
  EXPECT_THAT(error,
              HasSubstr("import.yaml: bags: missing: give a BAG argument or "
                        "list the recordings in the config"));
  options.bags_hint = "give paths";  // Python's import_bag.
  EXPECT_FALSE(LoadInput(config.path, options, &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("import.yaml: bags: missing: give paths or"));
  // A dataset without a config goes to LoadDataset, which names what is
  // missing.
  EXPECT_FALSE(LoadInput(dir, InputOptions(), &dataset, nullptr, nullptr));
  EXPECT_FALSE(LoadInput(dir, InputOptions(), &dataset, nullptr, &error));
  EXPECT_THAT(error, HasSubstr("dataset.yaml: missing"));
}

// A dataset directory goes from the detection straight to the dataset
// reader, with LoadDataset's refusals, each at once (a FIFO is not read):
// dataset.yaml a FIFO or a directory, named without the path's trailing
// slash; and one that is whole loads.
TEST(LoadInput, ADatasetDirectoryGetsTheDatasetReadersRefusals) {
  const std::string root = ::odocal::testing::MakeTempDir("input_dataset");
  std::filesystem::create_directories(root + "/fifo");
  ASSERT_EQ(::mkfifo((root + "/fifo/dataset.yaml").c_str(), 0600), 0);
  std::filesystem::create_directories(root + "/dir/dataset.yaml");
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(
      LoadInput(root + "/fifo/", InputOptions(), &dataset, nullptr, &error));
  EXPECT_EQ(error,
            root +
                "/fifo/dataset.yaml: cannot open file: not a regular file (a "
                "FIFO)");
  EXPECT_FALSE(
      LoadInput(root + "/dir", InputOptions(), &dataset, nullptr, &error));
  EXPECT_EQ(error,
            root +
                "/dir/dataset.yaml: cannot open file: not a regular file (a "
                "directory)");
  const std::string whole = root + "/whole";
  std::filesystem::create_directories(whole);
  std::ofstream(whole + "/dataset.yaml")
      << "format: odocal/1\n"
         "robot: {counts_per_rev: 100, wheel_diameter_m: 0.1, "
         "wheelbase_m: 0.3}\n"
         "experiment: {type: umbmark, side_m: 1.0}\n"
         "runs:\n"
         "  - {id: cw, direction: cw, encoders: cw.csv, end: {x_m: 0, y_m: "
         "0}}\n"
         "  - {id: ccw, direction: ccw, encoders: cw.csv, end: {x_m: 0, y_m: "
         "0}}\n";
  std::ofstream(whole + "/cw.csv") << "t_s,left_ticks,right_ticks\n0,0,0\n"
                                      "1,5,6\n";
  ASSERT_TRUE(LoadInput(whole, InputOptions(), &dataset, nullptr, &error))
      << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  EXPECT_EQ(dataset.runs[1].encoders[1].right_ticks, 6);
}

}  // namespace
}  // namespace odocal
