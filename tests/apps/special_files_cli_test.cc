// Files that are no regular file (a FIFO, /dev/zero) where the binary reads
// one, bags whose names carry control characters, and a metadata.yaml that
// is YAML but not rosbag2's: each is bad input, one line on stderr, exit 3,
// in bounded time (every run is killed after kLimit_s: a hang fails).
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::CliResult;
using ::testing::HasSubstr;
using testing::MakeTempDir;
using testing::RunOdocalWithin;
using testing::ShellQuote;

// Each refusal below takes milliseconds; a blocked open never ends.
constexpr int kLimit_s = 20;
const std::string kDataset = ODOCAL_DATASETS_DIR "/sim-noisy-2m";

std::string MakeFifo(const std::string& name) {
  const std::string path = MakeTempDir("special") + "/" + name;
  EXPECT_EQ(mkfifo(path.c_str(), 0600), 0);
  return path;
}

void ExpectOneLineRefusal(const CliResult& cli, const std::string& message) {
  EXPECT_EQ(cli.exit_code, 3) << cli.err;
  EXPECT_THAT(cli.err, HasSubstr(message));
  EXPECT_EQ(cli.err.find('\n'), cli.err.size() - 1) << cli.err;
}

TEST(SpecialFilesCli, ValidateRefusesAFifoAndDevZeroAsTheCalibration) {
  const std::string fifo = MakeFifo("calibration.json");
  ExpectOneLineRefusal(
      RunOdocalWithin(kLimit_s,
                      "validate " + ShellQuote(fifo) + " " + kDataset),
      "calibration.json: cannot open file: not a regular file (a FIFO)");
  ExpectOneLineRefusal(
      RunOdocalWithin(kLimit_s, "validate /dev/zero " + kDataset),
      "/dev/zero: cannot open file: not a regular file (a character "
      "device)");
}

TEST(SpecialFilesCli, BagInfoRefusesAFifoAsTheBagAndAsMetadata) {
  const std::string fifo = MakeFifo("drive.mcap");
  ExpectOneLineRefusal(
      RunOdocalWithin(kLimit_s, "bag-info " + ShellQuote(fifo)),
      "drive.mcap: cannot open file: not a regular file (a "
      "FIFO)");
  const std::string dir = MakeTempDir("special") + "/rosbag2";
  ASSERT_EQ(mkdir(dir.c_str(), 0700), 0);
  ASSERT_EQ(mkfifo((dir + "/metadata.yaml").c_str(), 0600), 0);
  ExpectOneLineRefusal(RunOdocalWithin(kLimit_s, "bag-info " + ShellQuote(dir)),
                       "metadata.yaml: cannot open file: not a regular file "
                       "(a FIFO)");
}

TEST(SpecialFilesCli, BatchRefusesAFifoAsADatasetAndAsTheManifest) {
  const std::string dir = MakeTempDir("special");
  const std::string fifo = MakeFifo("dataset");
  const CliResult dataset =
      RunOdocalWithin(kLimit_s,
                      "batch --jsonl=" + ShellQuote(dir + "/out.jsonl") + " " +
                          ShellQuote(fifo) + " " + kDataset);
  EXPECT_EQ(dataset.exit_code, 4) << dataset.err;  // One failed, one did not.
  const std::string lines = testing::ReadFile(dir + "/out.jsonl");
  EXPECT_THAT(lines, HasSubstr("\"input\":\"" + fifo + "\""));
  const std::string manifest = MakeFifo("manifest.txt");
  ExpectOneLineRefusal(
      RunOdocalWithin(kLimit_s,
                      "batch --jsonl=" + ShellQuote(dir + "/m.jsonl") +
                          " --manifest=" + ShellQuote(manifest)),
      "manifest.txt: cannot open file: not a regular file (a FIFO)");
}

// A mangled metadata.yaml (a scalar where rosbag2 writes a map) is bad input
// with one line naming the file, not an internal error (exit 4).
TEST(SpecialFilesCli, BagInfoRefusesMangledMetadataAsBadInput) {
  const std::string dir = MakeTempDir("special") + "/rosbag2";
  ASSERT_EQ(mkdir(dir.c_str(), 0700), 0);
  std::ofstream(dir + "/metadata.yaml") << "just a scalar\n";
  ExpectOneLineRefusal(RunOdocalWithin(kLimit_s, "bag-info " + ShellQuote(dir)),
                       "metadata.yaml: no 'rosbag2_bagfile_information' map");
  std::ofstream(dir + "/metadata.yaml")
      << "rosbag2_bagfile_information:\n  storage_identifier: \"x\\ny\\x1b\"\n";
  const CliResult forged =
      RunOdocalWithin(kLimit_s, "bag-info " + ShellQuote(dir));
  ExpectOneLineRefusal(forged, "storage_identifier 'x\\x0ay\\x1b'");
  EXPECT_EQ(forged.err.find('\x1b'), std::string::npos);
}

// A topic name from the file with a newline, a tab and ESC: bag-info's table
// keeps it on its one row (PrintableText), so no row can be forged. The MCAP
// is written by @mcap/core (tests/bag/fixtures/write_mcap.js).
TEST(SpecialFilesCli, BagInfoShowsControlCharactersInNamesAsEscapes) {
  const std::string dir = MakeTempDir("special");
  const std::string spec = dir + "/spec.json";
  std::ofstream(spec)
      << R"({"topics": [{"topic": "/a\n/forged\tsensor_msgs/JointState\t9\u001b[2J",)"
      << R"( "type": "sensor_msgs/JointState"}], "messages": []})";
  const std::string mcap = dir + "/forged.mcap";
  const std::string command =
      std::string(ODOCAL_NODE) + " " +
      ShellQuote(std::string(ODOCAL_BAG_FIXTURES_DIR) + "/write_mcap.js") +
      " " + ShellQuote(spec) + " " + ShellQuote(mcap);
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const CliResult info =
      RunOdocalWithin(kLimit_s, "bag-info " + ShellQuote(mcap));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  // The summary line, the column header, one topic row, "no messages".
  size_t lines = 0;
  for (char c : info.out) lines += c == '\n';
  EXPECT_EQ(lines, 4u) << info.out;
  EXPECT_THAT(
      info.out,
      HasSubstr("/a\\x0a/forged\\x09sensor_msgs/JointState\\x099\\x1b[2J\t"));
  EXPECT_EQ(info.out.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace odocal
