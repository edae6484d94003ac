// Outputs are all or nothing, and unusual names survive a round trip
// (CONTRACT "Exit status and errors").
#include <string>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

TEST(CalibrateOutputs, AFailingReportLeavesNoJsonOrRosFileEither) {
  const std::string dir = MakeTempDir("outputs");
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dir + "/data") +
                      " --runs_per_direction=1")
                .exit_code,
            0);
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dir + "/data") +
                " --json=" + ShellQuote(dir + "/out.json") +
                " --ros_params=" + ShellQuote(dir + "/ros.yaml") +
                " --report=" + ShellQuote(dir + "/missing/report.svg"));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_FALSE(FileExists(dir + "/out.json"));
  EXPECT_FALSE(FileExists(dir + "/ros.yaml"));
  EXPECT_FALSE(FileExists(dir + "/missing/report.svg"));
}

TEST(WriteDataset, QuotesBackslashesAndPathCharactersReadBack) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 1.0;
  options.runs_per_direction = 1;
  options.name = "robot \"7\" a\\q";
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  dataset.runs[0].id = "../cw/01";
  dataset.runs[1].id = "ccw 01";
  const std::string dir = MakeTempDir("quoted") + "/data";
  ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
  EXPECT_EQ(loaded.name, options.name);
  ASSERT_EQ(loaded.runs.size(), 2u);
  EXPECT_EQ(loaded.runs[0].id, "../cw/01");
  EXPECT_EQ(loaded.runs[1].id, "ccw 01");
  // The logs were written inside the dataset directory, not beside it.
  EXPECT_TRUE(FileExists(dir + "/run-1.csv"));
  EXPECT_TRUE(FileExists(dir + "/run-2.csv"));
  EXPECT_EQ(loaded.runs[0].encoders.size(), dataset.runs[0].encoders.size());
}

TEST(CalibrateOutputs, InvalidUtf8InTheNameIsReplacedNotACrash) {
  const std::string dir = MakeTempDir("utf8") + "/data";
  ASSERT_EQ(RunOdocal("simulate --runs_per_direction=1 --out=" +
                      ShellQuote(dir) + " --name=" + ShellQuote("bad\xff"))
                .exit_code,
            0);
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dir) +
                " --methods=umbmark --json=" + ShellQuote(dir + "/out.json"));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  // U+FFFD (EF BF BD) stands where the byte 0xFF was.
  EXPECT_NE(ReadFile(dir + "/out.json").find("bad\xef\xbf\xbd"),
            std::string::npos);
  EXPECT_EQ(RunOdocal("info " + ShellQuote(dir) +
                      " --json=" + ShellQuote(dir + "/info.json"))
                .exit_code,
            0);
}

}  // namespace
}  // namespace odocal::testing
