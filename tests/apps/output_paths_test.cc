// Output paths of every command (docs/cli.md, "Outputs"): "-" is stdout,
// devices and FIFOs are written in place, outputs never share a path or
// overwrite an input, several outputs are all or nothing, the umask is
// honoured, a failed write to stdout is an error.
#include <sys/stat.h>
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/shell_util.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

const std::string kDatasetDir =
    std::string(ODOCAL_DATASETS_DIR) + "/sim-noisy-2m";
const std::string kDataset = ShellQuote(kDatasetDir);
const std::string kFast = " --methods=umbmark,coupled";

TEST(OutputPaths, DashIsStdoutForEveryOutputFlag) {
  const std::string dir = MakeTempDir("dash");
  // The file written to a path is what "-" prints: the same bytes.
  for (const char* flag : {"json", "ros_params", "report"}) {
    const std::string file = dir + "/" + flag;
    const CliResult to_file = RunOdocal("calibrate " + kDataset + kFast +
                                        " --" + flag + "=" + ShellQuote(file));
    ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
    const CliResult to_stdout =
        RunOdocal("calibrate " + kDataset + kFast + " --" + flag + "=-");
    ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
    EXPECT_EQ(to_stdout.out, ReadFile(file)) << flag;
    EXPECT_FALSE(FileExists("-"));
  }
  const CliResult info = RunOdocal("info " + kDataset + " --json=-");
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(info.out).is_object());
  const CliResult batch =
      RunOdocal("batch --methods=umbmark --jsonl=- " + kDataset);
  EXPECT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(nlohmann::json::parse(batch.out).at("input"), kDatasetDir);
  const CliResult design = RunOdocal(
      "design-track --trials=2 --sides_m=1 --methods=umbmark --json=-");
  EXPECT_EQ(design.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(design.out).at("format"), "odocal-design/1");
}

TEST(OutputPaths, DevicesAndFifosAreWrittenInPlace) {
  const CliResult null_json = RunOdocal("calibrate " + kDataset + kFast +
                                        " --json=/dev/null --report=/dev/null");
  EXPECT_EQ(null_json.exit_code, 0) << null_json.err;
  struct stat info;
  ASSERT_EQ(::stat("/dev/null", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
  // /dev/stderr (a link to the regular file RunOdocal redirects to): written
  // into, the link left alone (stdout would be shared with the summary).
  const CliResult dev_stderr =
      RunOdocal("info " + kDataset + " --json=/dev/stderr");
  EXPECT_EQ(dev_stderr.exit_code, 0) << dev_stderr.err;
  EXPECT_NE(dev_stderr.err.find("\"odocal_version\""), std::string::npos);
  ASSERT_EQ(::lstat("/dev/stderr", &info), 0);
  EXPECT_TRUE(S_ISLNK(info.st_mode));
  const std::string fifo = MakeTempDir("fifo") + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string copy = fifo + ".copy";
  // A reader in the background, then the writer: the FIFO stays a FIFO.
  std::string err;
  EXPECT_EQ(RunScript("cat " + ShellQuote(fifo) + " >" + ShellQuote(copy) +
                          " & \"$ODOCAL\" info " + kDataset +
                          " --json=" + ShellQuote(fifo) + " >/dev/null && wait",
                      &err),
            0)
      << err;
  ASSERT_EQ(::stat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  EXPECT_NE(ReadFile(copy).find("\"odocal_version\""), std::string::npos);
}

TEST(OutputPaths, TwoOutputsMayNotShareAPathNorOverwriteAnInput) {
  const std::string dir = MakeTempDir("clash");
  const std::string same = ShellQuote(dir + "/out");
  for (const std::string& args :
       {"calibrate " + kDataset + " --json=" + same + " --report=" + same,
        "calibrate " + kDataset + " --json=- --ros_params=-",
        "calibrate " + kDataset + " --json=" + same +
            " --ros_params=" + ShellQuote(dir + "/./out"),
        "calibrate " + kDataset +
            " --json=" + ShellQuote(kDatasetDir + "/dataset.yaml"),
        "calibrate " + kDataset +
            " --report=" + ShellQuote(kDatasetDir + "/cw-01.csv"),
        "info " + kDataset + " --json=" + kDataset,
        "batch --jsonl=" + ShellQuote(kDatasetDir + "/dataset.yaml") + " " +
            kDataset,
        "design-track --json=" + same + " --report=" + same}) {
    const CliResult result = RunOdocal(args);
    EXPECT_EQ(result.exit_code, 2) << args << "\n" << result.err;
    EXPECT_TRUE(result.err.find("both write to") != std::string::npos ||
                result.err.find("would overwrite the input") !=
                    std::string::npos)
        << result.err;
  }
  EXPECT_FALSE(FileExists(dir + "/out"));
  // The manifest of a batch is an input too.
  const std::string manifest = dir + "/fleet.txt";
  std::ofstream(manifest) << kDatasetDir << "\n";
  const CliResult batch = RunOdocal("batch --manifest=" + ShellQuote(manifest) +
                                    " --jsonl=" + ShellQuote(manifest));
  EXPECT_EQ(batch.exit_code, 2) << batch.err;
  EXPECT_EQ(ReadFile(manifest), kDatasetDir + "\n");
}

// The batch check resolves a dataset directory once and the files under it
// from that (docs/performance.md, "Issue 29"): a run log reached through a
// symbolic link to the directory, through "missing/..", in a subdirectory,
// or itself a symbolic link is still an input, whether the output exists
// (same inode) or not (same resolved path).
TEST(OutputPaths, BatchRefusesAnInputReachedThroughLinksOrDotDot) {
  const std::string dir = MakeTempDir("batch-inputs");
  const std::string data = dir + "/data";
  std::filesystem::copy(kDatasetDir, data);
  std::filesystem::create_directory(data + "/logs");
  std::filesystem::copy_file(data + "/cw-05.csv", data + "/logs/cw-05.csv");
  std::filesystem::create_directory_symlink(data, dir + "/alias");
  std::filesystem::create_symlink(dir + "/target.csv", data + "/linked.csv");
  std::ofstream(dir + "/target.csv") << "t_s\n";
  struct Case {
    std::string jsonl;  // The output.
    std::string input;  // The dataset argument.
  };
  for (const Case& c : std::vector<Case>{
           {dir + "/alias/cw-01.csv", data},  // Exists: same inode.
           {data + "/missing/../cw-02.csv", dir + "/alias"},  // Resolved path.
           {data + "/logs/missing/../cw-05.csv", dir + "/alias"},
           {dir + "/target.csv", data},  // A linked run file, existing.
           {dir + "/alias/dataset.yaml", dir + "/alias"}}) {
    const std::string before = ReadFile(c.jsonl);
    const CliResult result = RunOdocal("batch --jsonl=" + ShellQuote(c.jsonl) +
                                       " " + ShellQuote(c.input) + kFast);
    EXPECT_EQ(result.exit_code, 2) << c.jsonl << "\n" << result.err;
    EXPECT_NE(result.err.find("would overwrite the input"), std::string::npos)
        << result.err;
    EXPECT_EQ(ReadFile(c.jsonl), before) << c.jsonl;
  }
  // A new file beside the inputs is no input.
  const CliResult ok =
      RunOdocal("batch --jsonl=" + ShellQuote(dir + "/alias/../out.jsonl") +
                " " + ShellQuote(dir + "/alias") + kFast);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(OutputPaths,
     BatchChecksAManifestOfManyInputsInPartsAndNamesTheFirstMatch) {
  // 200 dataset directories (the check runs before any is read, so they
  // need not load): with --jobs=2 the inputs are checked in two parts of
  // 100. The output is a run file of directory 150 (the second part); in
  // the second manifest it is also reached at position 40 through a
  // linked directory, and that earlier input is the one named.
  const std::string dir = MakeTempDir("batch-many-inputs");
  std::vector<std::string> inputs;
  for (int k = 0; k < 200; ++k) {
    const std::string robot = dir + "/robot-" + std::to_string(k);
    std::filesystem::create_directory(robot);
    std::ofstream(robot + "/dataset.yaml") << "name: robot\n";
    std::ofstream(robot + "/cw-01.csv") << "t_s,left_ticks,right_ticks\n";
    inputs.push_back(robot);
  }
  const std::string output = inputs[150] + "/cw-01.csv";
  std::filesystem::create_directory_symlink(inputs[150], dir + "/alias");
  std::vector<std::string> with_alias = inputs;
  with_alias[40] = dir + "/alias";
  struct Case {
    std::vector<std::string> manifest;
    std::string named;  // The input the message names.
  };
  for (const Case& c : std::vector<Case>{
           {inputs, output}, {with_alias, dir + "/alias/cw-01.csv"}}) {
    std::ofstream manifest(dir + "/manifest.txt");
    for (const std::string& input : c.manifest) manifest << input << "\n";
    manifest.close();
    const std::string before = ReadFile(output);
    for (int jobs : {1, 2}) {
      const CliResult result =
          RunOdocal("batch --jobs=" + std::to_string(jobs) +
                    " --jsonl=" + ShellQuote(output) +
                    " --manifest=" + ShellQuote(dir + "/manifest.txt") + kFast);
      EXPECT_EQ(result.exit_code, 2) << result.err;
      EXPECT_NE(result.err.find("would overwrite the input " + c.named + "\n"),
                std::string::npos)
          << "jobs " << jobs << ": " << result.err;
      EXPECT_EQ(ReadFile(output), before);
    }
  }
}

TEST(OutputPaths, OutputsAreAllOrNothingWhenTheLastRenameFails) {
  const std::string dir = MakeTempDir("rename");
  std::ofstream(dir + "/out.json") << "previous\n";
  // The report target is a directory: its rename fails after the JSON and
  // the ROS file were renamed; both must be as before (and no temporary
  // left behind).
  ASSERT_EQ(::mkdir((dir + "/report.svg").c_str(), 0755), 0);
  const CliResult result =
      RunOdocal("calibrate " + kDataset + kFast +
                " --json=" + ShellQuote(dir + "/out.json") +
                " --ros_params=" + ShellQuote(dir + "/ros.yaml") +
                " --report=" + ShellQuote(dir + "/report.svg"));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("report.svg"), std::string::npos) << result.err;
  EXPECT_EQ(ReadFile(dir + "/out.json"), "previous\n");
  EXPECT_FALSE(FileExists(dir + "/ros.yaml"));
  // RunOdocal captures the output of the last command of its line: ls.
  const CliResult listing =
      RunOdocal("--version >/dev/null; ls -A " + ShellQuote(dir));
  EXPECT_EQ(listing.out, "out.json\nreport.svg\n") << listing.out;
}

TEST(OutputPaths, FilesHonourTheUmask) {
  const std::string dir = MakeTempDir("umask");
  const mode_t previous = ::umask(027);  // Inherited by the command.
  const CliResult calibrate =
      RunOdocal("calibrate " + kDataset + kFast +
                " --json=" + ShellQuote(dir + "/a.json"));
  const CliResult batch = RunOdocal(
      "batch --methods=umbmark --jsonl=" + ShellQuote(dir + "/b.jsonl") + " " +
      kDataset);
  ::umask(previous);
  ASSERT_EQ(calibrate.exit_code, 0) << calibrate.err;
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  for (const char* name : {"/a.json", "/b.jsonl"}) {
    struct stat info;
    ASSERT_EQ(::stat((dir + name).c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 0777, 0640u) << name;  // 0666 & ~027.
  }
}

TEST(OutputPaths, AWriteErrorOnStdoutOrADeviceIsNotExitZero) {
  for (const std::string& args :
       {"info " + kDataset,
        "calibrate " + kDataset + kFast,
        "batch --methods=umbmark --jsonl=- " + kDataset,
        "info " + kDataset + " --json=-"}) {
    std::string err;
    const int status = RunScript("\"$ODOCAL\" " + args + " >/dev/full", &err);
    EXPECT_EQ(status, 3) << args << "\n" << err;
    EXPECT_NE(err.find("cannot write"), std::string::npos) << args << "\n"
                                                           << err;
  }
  const CliResult device = RunOdocal("info " + kDataset + " --json=/dev/full");
  EXPECT_EQ(device.exit_code, 3) << device.err;
  EXPECT_NE(device.err.find("/dev/full: cannot write"), std::string::npos)
      << device.err;
}

TEST(OutputPaths, SimulateCreatesTheParentDirectories) {
  const std::string dir = MakeTempDir("parents") + "/a/b/c";
  const CliResult result =
      RunOdocal("simulate --runs_per_direction=1 --out=" + ShellQuote(dir));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(FileExists(dir + "/dataset.yaml"));
}

}  // namespace
}  // namespace odocal::testing
