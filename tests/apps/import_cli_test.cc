// `odocal import`, `bag-info` and the --config of calibrate, batch and
// validate through the real binary: every refusal that needs no readable bag
// (usage errors exit 2, config and input errors exit 3 with one line naming
// the file and key, and no output written). The runs through real bags are
// in import_bag_cli_test.cc.
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

using ::testing::HasSubstr;

const std::string kDataset = ODOCAL_DATASETS_DIR "/sim-noisy-2m";

constexpr char kConfig[] =
    R"(robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 2.0}
wheels: {source: joint_state, topic: /joint_states, left_joint: l, right_joint: r}
ground_truth: {source: pose, topic: /mocap}
)";

struct Files {
  std::string dir, config, bag;
};

// A config and a file that starts like an MCAP bag.
Files MakeFiles(const std::string& tag, const std::string& config) {
  Files files;
  files.dir = MakeTempDir(tag);
  files.config = files.dir + "/import.yaml";
  files.bag = files.dir + "/session.mcap";
  std::ofstream(files.config) << config;
  std::ofstream(files.bag, std::ios::binary) << "\x89MCAP0\r\n";
  return files;
}

// Exit 3, one line on stderr containing 'message', and no --out written.
void ExpectInputError(const CliResult& result,
                      const std::string& message,
                      const std::string& out_dir = "") {
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_THAT(result.err, HasSubstr(message));
  EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  if (!out_dir.empty()) {
    EXPECT_FALSE(FileExists(out_dir));
  }
}

TEST(ImportCli, UsageErrorsExitTwo) {
  const Files files = MakeFiles("import_usage", kConfig);
  const std::string bag = ShellQuote(files.bag);
  const std::string config = " --config=" + ShellQuote(files.config);
  EXPECT_EQ(RunOdocal("import").exit_code, 2);
  EXPECT_EQ(RunOdocal("import " + bag + " --dry_run").exit_code, 2);
  const CliResult neither = RunOdocal("import " + bag + config);
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_THAT(neither.err, HasSubstr("give --out=DIR or --dry_run"));
  EXPECT_EQ(RunOdocal("import " + bag + config +
                      " --dry_run --out=" + ShellQuote(files.dir + "/out"))
                .exit_code,
            2);
  const CliResult over = RunOdocal("import " + bag + config +
                                   " --out=" + ShellQuote(files.config));
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_THAT(over.err, HasSubstr("would overwrite the input"));
  EXPECT_EQ(RunOdocal("bag-info").exit_code, 2);
  EXPECT_EQ(RunOdocal("bag-info " + bag + " --jobs=2").exit_code, 2);
}

TEST(ImportCli, ConfigErrorsNameFileKeyAndLine) {
  std::string text = kConfig;
  text.replace(text.find("topic: /mocap"), 13, "topic: /mocap, frame: world");
  const Files files = MakeFiles("import_config", text);
  const std::string out = files.dir + "/out";
  ExpectInputError(RunOdocal("import " + ShellQuote(files.bag) +
                             " --config=" + ShellQuote(files.config) +
                             " --out=" + ShellQuote(out)),
                   "import.yaml: ground_truth.frame: unknown key (expected "
                   "one of: child_frame, clock_offset_s, drifts, mount, "
                   "parent_frame,",
                   out);
  ExpectInputError(
      RunOdocal("import " + ShellQuote(files.bag) + " --config=" +
                ShellQuote(files.dir + "/missing.yaml") + " --dry_run"),
      "missing.yaml: cannot open file: no such file");
}

TEST(ImportCli, InputThatIsNotABagIsRefused) {
  const Files files = MakeFiles("import_not_bag", kConfig);
  ExpectInputError(RunOdocal("import " + ShellQuote(kDataset) + " --config=" +
                             ShellQuote(files.config) + " --dry_run"),
                   "sim-noisy-2m: not a ROS bag");
}

TEST(CalibrateCli, ABagNeedsConfigAndADatasetRefusesIt) {
  const Files files = MakeFiles("calibrate_bag_config", kConfig);
  ExpectInputError(RunOdocal("calibrate " + ShellQuote(files.bag)),
                   "session.mcap: a ROS bag; give --config=FILE");
  ExpectInputError(RunOdocal("calibrate " + ShellQuote(kDataset) +
                             " --config=" + ShellQuote(files.config)),
                   "sim-noisy-2m: not a ROS bag");
  const std::string json = files.dir + "/result.json";
  std::string bad = kConfig;
  bad.replace(bad.find("side_m: 2.0"), 11, "side_m: -2");
  std::ofstream(files.config) << bad;
  ExpectInputError(
      RunOdocal("calibrate " + ShellQuote(files.bag) + " --config=" +
                ShellQuote(files.config) + " --json=" + ShellQuote(json)),
      "import.yaml: experiment.side_m: must be positive, got \"-2\" (line 2)");
  EXPECT_FALSE(FileExists(json));
}

TEST(ValidateCli, ABagNeedsConfig) {
  const Files files = MakeFiles("validate_bag_config", kConfig);
  const std::string calibration = files.dir + "/calibration.json";
  ASSERT_EQ(RunOdocal("calibrate " + ShellQuote(kDataset) +
                      " --methods=umbmark --json=" + ShellQuote(calibration))
                .exit_code,
            0);
  ExpectInputError(RunOdocal("validate " + ShellQuote(calibration) + " " +
                             ShellQuote(files.bag) + " --method=umbmark"),
                   "session.mcap: a ROS bag; give --config=FILE");
}

TEST(BatchCli, ABagWithoutConfigIsAFailureLineAndTheOthersGoOn) {
  const Files files = MakeFiles("batch_bag_config", kConfig);
  const std::string jsonl = files.dir + "/out.jsonl";
  const CliResult result =
      RunOdocal("batch --methods=umbmark --jsonl=" + ShellQuote(jsonl) + " " +
                ShellQuote(files.bag) + " " + ShellQuote(kDataset));
  EXPECT_EQ(result.exit_code, 4) << result.err;
  const std::string lines = ReadFile(jsonl);
  EXPECT_THAT(lines, HasSubstr("a ROS bag; give --config=FILE"));
  EXPECT_THAT(lines, HasSubstr("\"input\":\"" + kDataset + "\""));
}

}  // namespace
}  // namespace odocal::testing
