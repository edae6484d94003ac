// The command line on gflags (apps/command_flags.h, apps/common_flags.h):
// per-command flags, --help in three spellings, defaults from the library's
// options structs, usage errors naming the flag, the version everywhere.
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/refinement.h"
#include "odocal/track_design.h"
#include "odocal/version.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

const std::string kDataset =
    ShellQuote(std::string(ODOCAL_DATASETS_DIR) + "/sim-noisy-2m");

TEST(CommandLine, HelpHasThreeSpellingsThatPrintTheSameText) {
  for (const char* command :
       {"simulate", "info", "calibrate", "batch", "design-track"}) {
    const CliResult dashes = RunOdocal(std::string(command) + " --help");
    EXPECT_EQ(dashes.exit_code, 0) << command;
    EXPECT_EQ(dashes.out.rfind(std::string("usage: odocal ") + command, 0), 0u)
        << dashes.out;
    EXPECT_EQ(RunOdocal(std::string(command) + " -h").out, dashes.out);
    EXPECT_EQ(RunOdocal(std::string("help ") + command).out, dashes.out);
  }
}

TEST(CommandLine, HelpListsOnlyTheFlagsOfItsCommand) {
  const std::string simulate = RunOdocal("simulate --help").out;
  EXPECT_NE(simulate.find("--side_m"), std::string::npos);
  EXPECT_EQ(simulate.find("--jobs"), std::string::npos) << simulate;
  EXPECT_EQ(simulate.find("--e_b_min"), std::string::npos) << simulate;
  const std::string info = RunOdocal("info --help").out;
  EXPECT_NE(info.find("--json"), std::string::npos);
  EXPECT_EQ(info.find("--methods"), std::string::npos) << info;
  // Nothing gflags or glog register on their own (--logtostderr, --v in
  // info, --flagfile).
  EXPECT_EQ(info.find("logtostderr"), std::string::npos) << info;
  EXPECT_EQ(info.find("flagfile"), std::string::npos) << info;
}

TEST(CommandLine, DefaultsComeFromTheLibrarysOptionsStructs) {
  const std::string calibrate = RunOdocal("calibrate --help").out;
  const RefinementOptions refinement;
  // The box printed as the shortest round trip of the struct's doubles.
  EXPECT_NE(calibrate.find("lower bound of E_b (default: 0.8)"),
            std::string::npos)
      << calibrate;
  EXPECT_DOUBLE_EQ(refinement.box.e_b_min, 0.8);
  EXPECT_NE(calibrate.find(
                "(default: " + std::to_string(refinement.max_iterations) + ")"),
            std::string::npos);
  // design-track's own default of the shared --e_b: DesignOptions' 0.96,
  // simulate's: 1 (ErrorParams).
  const DesignOptions design;
  EXPECT_DOUBLE_EQ(design.errors.e_b, 0.96);
  EXPECT_NE(RunOdocal("design-track --help")
                .out.find("true E_b = b_actual/b_nominal (default: 0.96)"),
            std::string::npos);
  EXPECT_NE(RunOdocal("simulate --help")
                .out.find("true E_b = b_actual/b_nominal (default: 1)"),
            std::string::npos);
}

TEST(CommandLine, AFlagOfAnotherCommandIsAUsageErrorNamingIt) {
  const CliResult result = RunOdocal("calibrate " + kDataset + " --trials=3");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--trials is not a flag of calibrate"),
            std::string::npos)
      << result.err;
  EXPECT_TRUE(result.out.empty());
}

TEST(CommandLine, UnknownFlagsAndBadValuesAreUsageErrorsNamingTheFlag) {
  const CliResult unknown = RunOdocal("info " + kDataset + " --bogus");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown flag --bogus"), std::string::npos);
  const CliResult bad = RunOdocal("calibrate " + kDataset + " --e_b_min=abc");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--e_b_min: bad value \"abc\""), std::string::npos)
      << bad.err;
  const CliResult missing = RunOdocal("calibrate " + kDataset + " --json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--json needs a value"), std::string::npos);
}

TEST(CommandLine, BoolFlagsTakeTheNoPrefixAndTheSpaceSeparatedValueForm) {
  const std::string dir = MakeTempDir("flags-forms");
  const CliResult spaced =
      RunOdocal("simulate --out " + ShellQuote(dir + "/a") +
                " --runs_per_direction 1 --noprogress");
  // --progress is not a flag of simulate, with or without "no".
  EXPECT_EQ(spaced.exit_code, 2) << spaced.err;
  const CliResult ok = RunOdocal("simulate --out " + ShellQuote(dir + "/a") +
                                 " --runs_per_direction 1");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ReadFile(dir + "/a/dataset.yaml").find("cw-01"), std::string::npos);
}

TEST(CommandLine, VersionIsTheLibrarysAndInEveryJson) {
  const CliResult version = RunOdocal("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, std::string("odocal ") + kVersion + "\n");
  const CliResult info = RunOdocal("info " + kDataset + " --json=-");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out).at("odocal_version"), kVersion);
  const CliResult calibrate =
      RunOdocal("calibrate " + kDataset + " --methods=umbmark --json=-");
  ASSERT_EQ(calibrate.exit_code, 0) << calibrate.err;
  EXPECT_EQ(nlohmann::json::parse(calibrate.out).at("odocal_version"),
            kVersion);
  const CliResult design = RunOdocal(
      "design-track --trials=2 --sides_m=1 --methods=umbmark --json=-");
  ASSERT_EQ(design.exit_code, 0) << design.err;
  EXPECT_EQ(nlohmann::json::parse(design.out).at("odocal_version"), kVersion);
}

TEST(CommandLine, JobsZeroIsOnePerHardwareThreadInBatchAndDesignTrack) {
  // Same answer as --jobs=1 (the results do not depend on the jobs), exit 0.
  const std::string design =
      "design-track --trials=4 --sides_m=1,2 --methods=umbmark --json=-";
  const CliResult zero = RunOdocal(design + " --jobs=0");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  EXPECT_EQ(zero.out, RunOdocal(design + " --jobs=1").out);
  const std::string dir = MakeTempDir("jobs-zero");
  const CliResult batch =
      RunOdocal("batch --jobs=0 --methods=umbmark --jsonl=" +
                ShellQuote(dir + "/out.jsonl") + " " + kDataset);
  EXPECT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(RunOdocal("batch --jobs=-1 --jsonl=- " + kDataset).exit_code, 2);
}

}  // namespace
}  // namespace odocal::testing
