// `odocal calibrate --report=FILE.svg` through the real binary.
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

TEST(CalibrateReport, WritesTheSvgReportBesideTheTable) {
  const std::string dir = MakeTempDir("report-cli");
  const CliResult simulated = RunOdocal(
      "simulate --out=" + ShellQuote(dir + "/data") +
      " --runs_per_direction=2 --e_b=0.99 --e_d=1.01 --endpoint_std_m=0.01");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  const std::string svg_path = dir + "/report.svg";
  const CliResult result = RunOdocal("calibrate " + ShellQuote(dir + "/data") +
                                     " --report=" + ShellQuote(svg_path));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("umbmark"), std::string::npos) << result.out;
  const std::string svg = ReadFile(svg_path);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  for (const char* id :
       {"paths-cw", "paths-ccw", "scatter-cw", "scatter-ccw", "methods"}) {
    EXPECT_NE(svg.find(std::string("id=\"") + id + "\""), std::string::npos)
        << id;
  }
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(CalibrateReport, EmptyFileNameIsAUsageError) {
  const CliResult result = RunOdocal("calibrate /nonexistent --report=");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("--report"), std::string::npos) << result.err;
}

TEST(CalibrateReport, UnwritableReportIsExitThreeWithoutPartialFile) {
  const std::string dir = MakeTempDir("report-cli-bad");
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dir + "/data") +
                      " --runs_per_direction=1")
                .exit_code,
            0);
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dir + "/data") +
                " --report=" + ShellQuote(dir + "/missing/report.svg"));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("report.svg"), std::string::npos) << result.err;
  EXPECT_FALSE(FileExists(dir + "/missing/report.svg"));
}

}  // namespace
}  // namespace odocal::testing
