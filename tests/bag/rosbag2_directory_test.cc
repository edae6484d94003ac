#include "odocal/bag/rosbag2_directory.h"

#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Ros2SqliteFixture : public ::testing::Test {
 protected:
  fs::path Write(const std::string& schema,
                 const std::string& compression,
                 int files = 1,
                 bool with_vendor = true) {
    wheels_ = testing::MakeWheelSamples(40);
    poses_ = testing::MakePoseSamples(20);
    const fs::path path = dir_.path() / "recording";
    std::string log;
    EXPECT_TRUE(testing::WriteRos2SqliteFixture(
        testing::MakeSpec(wheels_, poses_, /*ros2=*/true, with_vendor),
        path,
        schema,
        compression,
        files,
        &log))
        << log;
    return path;
  }

  testing::ScratchDir dir_;
  std::vector<testing::WheelSample> wheels_;
  std::vector<testing::PoseSample> poses_;
};

TEST_F(Ros2SqliteFixture,
       ReadsEveryValueWithStoredDefinitionsAndAnyCompression) {
  for (const std::string compression : {"none", "message", "file"}) {
    SCOPED_TRACE(compression);
    const fs::path path = Write("jazzy", compression);
    std::vector<testing::DecodedMessage> messages;
    std::string error;
    ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
    testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
    fs::remove_all(path);
  }
}

TEST_F(Ros2SqliteFixture, DecodesStandardTypesWithoutStoredDefinitions) {
  for (const std::string compression : {"none", "message", "file"}) {
    SCOPED_TRACE(compression);
    // Humble's schema has no message_definitions table: the built-in
    // definitions decode JointState and PoseStamped.
    const fs::path path =
        Write("humble", compression, 1, /*with_vendor=*/false);
    std::vector<testing::DecodedMessage> messages;
    std::string error;
    ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
    testing::ExpectSpecValues(messages,
                              wheels_,
                              poses_,
                              /*ros2=*/true,
                              /*with_vendor=*/false);
    fs::remove_all(path);
  }
}

TEST_F(Ros2SqliteFixture, NamesTheVendorTypeItCannotDecodeWithoutDefinition) {
  const fs::path path = Write("humble", "none");
  EXPECT_THAT(testing::ReadError(path),
              HasSubstr("no definition of acme_msgs/msg/DriverStates in the "
                        "file, and odocal has none built in"));
}

TEST_F(Ros2SqliteFixture, ReadsSeveralFilesAsOneBag) {
  const fs::path path = Write("jazzy", "message", /*files=*/3);
  std::string error;
  auto reader = OpenRosbag2Directory(path, &error);
  ASSERT_NE(reader, nullptr) << error;
  EXPECT_EQ(reader->connections().size(), 3u);
  EXPECT_EQ(reader->format(), BagFormat::kRos2Sqlite);
  std::vector<testing::DecodedMessage> messages;
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
}

TEST_F(Ros2SqliteFixture, OpensOneDb3FileAndADirectoryWithoutMetadata) {
  const fs::path path = Write("jazzy", "none");
  const fs::path db3 = path / "recording_0.db3";
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(db3, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
  fs::remove(path / "metadata.yaml");
  messages.clear();
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
}

TEST_F(Ros2SqliteFixture, ReturnsMessagesInTimestampOrder) {
  const fs::path path = Write("jazzy", "none");
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  for (size_t i = 1; i < messages.size(); ++i) {
    EXPECT_LE(messages[i - 1].log_time_ns, messages[i].log_time_ns);
  }
}

TEST_F(Ros2SqliteFixture, RefusesACorruptCompressedMessage) {
  const fs::path path = Write("jazzy", "message");
  const fs::path db3 = path / "recording_0.db3";
  std::string bytes = testing::ReadFileBytes(db3);
  // Every zstd frame starts with the magic 28 B5 2F FD; break the first.
  const size_t frame = bytes.find("\x28\xB5\x2F\xFD");
  ASSERT_NE(frame, std::string::npos);
  bytes[frame + 1] = 0;
  testing::WriteFileBytes(db3, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("compression_mode: message"));
}

TEST_F(Ros2SqliteFixture, RefusesAFileCompressionBomb) {
  const fs::path path = Write("jazzy", "file");
  // 64 MiB of zeros, zstd-compressed by zstd-codec to about 6 KB: far more
  // than kMaxFileExpansion times its size.
  const fs::path zeros = dir_.path() / "zeros";
  fs::resize_file(path / "recording_0.db3.zstd", 0);
  { std::ofstream(zeros, std::ios::binary).close(); }
  fs::resize_file(zeros, uint64_t{64} << 20);
  std::string log;
  ASSERT_TRUE(testing::RunWriter(
      std::string(ODOCAL_NODE) + " " +
          testing::Quote(testing::FixturesDir() / "write_cdr.js") +
          " --zstd-file " + testing::Quote(zeros) + " " +
          testing::Quote(path / "recording_0.db3.zstd"),
      dir_.path() / "bomb.log",
      &log))
      << log;
  std::string error;
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("decompression bomb"));
  EXPECT_THAT(error, HasSubstr("recording_0.db3.zstd"));
}

TEST_F(Ros2SqliteFixture, RefusesMetadataNamingAMissingFileOrAnotherStorage) {
  const fs::path path = Write("jazzy", "none");
  const std::string yaml = testing::ReadFileBytes(path / "metadata.yaml");
  fs::remove(path / "recording_0.db3");
  std::string error;
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("no such file (listed in metadata.yaml)"));
  std::string other = yaml;
  other.replace(other.find("sqlite3"), 7, "rosbag_v2");
  testing::WriteFileBytes(path / "metadata.yaml", other);
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("storage_identifier 'rosbag_v2'"));
  testing::WriteFileBytes(path / "metadata.yaml",
                          "rosbag2_bagfile_information: [1, 2\n");
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("metadata.yaml: line"));
}

// metadata.yaml with its relative_file_paths list replaced by 'files'.
std::string WithFiles(std::string yaml, const std::vector<std::string>& files) {
  yaml = yaml.substr(0, yaml.find("  relative_file_paths:"));
  yaml += "  relative_file_paths:\n";
  for (const std::string& file : files) yaml += "    - " + file + "\n";
  return yaml;
}

// The path guard of the dataset loader (util/paths.h) holds for bags: a
// listed file must lie inside the recording's directory. The same storage
// file outside it (a copy beside the recording) would read fine.
TEST_F(Ros2SqliteFixture, RefusesListedFilesOutsideTheRecordingsDirectory) {
  const fs::path path = Write("jazzy", "none");
  fs::copy_file(path / "recording_0.db3", dir_.path() / "outside.db3");
  const std::string yaml = testing::ReadFileBytes(path / "metadata.yaml");
  const std::string absolute = (dir_.path() / "outside.db3").string();
  fs::create_symlink(dir_.path() / "outside.db3", path / "link.db3");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"../outside.db3", "(\"..\")"},
      {absolute, "(an absolute path)"},
      {"link.db3", "(a symbolic link)"}};
  for (const auto& [listed, how] : cases) {
    SCOPED_TRACE(listed);
    testing::WriteFileBytes(path / "metadata.yaml", WithFiles(yaml, {listed}));
    std::string error;
    EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
    EXPECT_THAT(error,
                HasSubstr("metadata.yaml: relative_file_paths[0]: '" + listed +
                          "' leads outside the recording's directory " + how));
  }
}

// One file listed twice (also as ./name) would count every message twice.
TEST_F(Ros2SqliteFixture, RefusesAFileListedTwice) {
  const fs::path path = Write("jazzy", "none");
  const std::string yaml = testing::ReadFileBytes(path / "metadata.yaml");
  testing::WriteFileBytes(
      path / "metadata.yaml",
      WithFiles(yaml, {"recording_0.db3", "./recording_0.db3"}));
  std::string error;
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error,
              HasSubstr("relative_file_paths[1]: './recording_0.db3' is "
                        "listed twice"));
}

// Two compressed split files of one base name in two folders: each is
// decompressed to its own temporary file, and every message is read.
TEST_F(Ros2SqliteFixture, ReadsTwoSplitFilesOfOneBaseName) {
  const fs::path path = Write("jazzy", "file", /*files=*/2);
  fs::create_directory(path / "b");
  fs::rename(path / "recording_1.db3.zstd",
             path / "b" / "recording_0.db3.zstd");
  const std::string yaml = testing::ReadFileBytes(path / "metadata.yaml");
  testing::WriteFileBytes(
      path / "metadata.yaml",
      WithFiles(yaml, {"recording_0.db3.zstd", "b/recording_0.db3.zstd"}));
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
}

// A FIFO as metadata.yaml or as a listed file is refused at once (opening
// it to read would wait for a writer forever).
TEST_F(Ros2SqliteFixture, RefusesAFifoAsMetadataOrAsAListedFile) {
  const fs::path path = Write("jazzy", "none");
  const std::string yaml = testing::ReadFileBytes(path / "metadata.yaml");
  ASSERT_EQ(mkfifo((path / "fifo.db3").c_str(), 0600), 0);
  testing::WriteFileBytes(path / "metadata.yaml",
                          WithFiles(yaml, {"fifo.db3"}));
  std::string error;
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error,
              HasSubstr("fifo.db3: cannot open file: not a regular "
                        "file (a FIFO)"));
  fs::remove(path / "metadata.yaml");
  ASSERT_EQ(mkfifo((path / "metadata.yaml").c_str(), 0600), 0);
  EXPECT_EQ(OpenRosbag2Directory(path, &error), nullptr);
  EXPECT_THAT(error,
              HasSubstr("metadata.yaml: cannot open file: not a "
                        "regular file (a FIFO)"));
}

// metadata.yaml that parses as YAML but not as rosbag2's layout (a scalar
// root, a map where a list belongs, a list of maps) is refused with one line
// naming the file, never an exception (the CLI's internal error, exit 4).
TEST_F(Ros2SqliteFixture, RefusesMangledMetadataWithOneLine) {
  const fs::path path = Write("jazzy", "none");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"just a scalar\n", "no 'rosbag2_bagfile_information' map"},
      {"- 1\n- 2\n", "no 'rosbag2_bagfile_information' map"},
      {"rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n"
       "  relative_file_paths: {a: 1}\n",
       "no relative_file_paths"},
      {"rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n"
       "  relative_file_paths:\n    - {a: 1}\n",
       "relative_file_paths[0]: expected a file name"},
      {"rosbag2_bagfile_information:\n  storage_identifier: [sqlite3]\n",
       "storage_identifier ''"}};
  for (const auto& [yaml, expected] : cases) {
    SCOPED_TRACE(yaml);
    testing::WriteFileBytes(path / "metadata.yaml", yaml);
    std::string error;
    std::unique_ptr<BagReader> reader;
    EXPECT_NO_THROW(reader = OpenRosbag2Directory(path, &error));
    EXPECT_EQ(reader, nullptr);
    EXPECT_THAT(error, HasSubstr("metadata.yaml: " + expected));
  }
}

TEST(Rosbag2Directory, RefusesADirectoryWithoutABag) {
  testing::ScratchDir dir;
  std::string error;
  EXPECT_EQ(OpenRosbag2Directory(dir.path(), &error), nullptr);
  EXPECT_THAT(error, HasSubstr("not a rosbag2 directory"));
}

}  // namespace
}  // namespace odocal::bag
