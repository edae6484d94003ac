// Smoke tests of `odocal design-track` through the real binary.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

using ::testing::HasSubstr;

// A small fast study: two sides, few trials, two methods.
const char kSmallStudy[] =
    "design-track --sides_m=1,2 --trials=6 --methods=umbmark,refined "
    "--seed=5 --noprogress";

TEST(DesignTrackCli, HelpListsEveryFlagOfTheIssue) {
  const CliResult result = RunOdocal("design-track --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* flag : {"--robot",
                           "--sides_m",
                           "--runs_per_direction",
                           "--e_b",
                           "--e_d",
                           "--diameter_model",
                           "--noise",
                           "--slip_std",
                           "--trials",
                           "--seed",
                           "--methods",
                           "--validation_side_m",
                           "--jobs",
                           "--json",
                           "--report",
                           "--wheel_diameter_m",
                           "--wheelbase_m",
                           "--counts_per_rev"}) {
    EXPECT_THAT(result.out, HasSubstr(flag));
  }
  EXPECT_THAT(RunOdocal("help").out, HasSubstr("design-track"));
}

TEST(DesignTrackCli, WritesTheDesignJsonAndTheReport) {
  const std::string dir = MakeTempDir("design_cli");
  const CliResult result = RunOdocal(std::string(kSmallStudy) +
                                     " --json=" + ShellQuote(dir + "/d.json") +
                                     " --report=" + ShellQuote(dir + "/d.svg"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("recommended side"));
  const nlohmann::json json = nlohmann::json::parse(ReadFile(dir + "/d.json"));
  EXPECT_EQ(json["format"], "odocal-design/1");
  EXPECT_EQ(json["trials"], 6);
  ASSERT_EQ(json["sides"].size(), 2u);
  EXPECT_EQ(json["sides"][0]["side_m"], 1.0);
  // Table 1 of the paper at 1 m.
  EXPECT_EQ(json["sides"][0]["endpoint_std_m"], 0.057);
  EXPECT_GT(json["sides"][1]["crlb"]["E_b_std"].get<double>(), 0.0);
  for (const char* key :
       {"E_b_rmse", "E_d_rmse", "E_b_bias", "E_d_bias", "validation_error_m"}) {
    EXPECT_TRUE(json["sides"][1]["methods"]["refined"][key].is_number()) << key;
    EXPECT_TRUE(json["sides"][1]["methods"]["umbmark"][key].is_number()) << key;
  }
  EXPECT_TRUE(json["recommended"]["refined"].is_number());
  EXPECT_TRUE(json["recommended"]["umbmark"].is_number());
  const std::string svg = ReadFile(dir + "/d.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr("refined"));
}

TEST(DesignTrackCli, JsonIsIdenticalForAnyNumberOfJobs) {
  const CliResult one =
      RunOdocal(std::string(kSmallStudy) + " --json=- --jobs=1");
  const CliResult two =
      RunOdocal(std::string(kSmallStudy) + " --json=- --jobs=2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_THAT(one.out, HasSubstr("odocal-design/1"));
}

TEST(DesignTrackCli, TakesTheRobotFromADataset) {
  const std::string dir = MakeTempDir("design_robot") + "/robot";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dir) +
                      " --wheelbase_m=0.5 --wheel_diameter_m=0.1"
                      " --runs_per_direction=1")
                .exit_code,
            0);
  const CliResult result = RunOdocal(std::string(kSmallStudy) +
                                     " --json=- --robot=" + ShellQuote(dir));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["robot"]["wheelbase_m"], 0.5);
  EXPECT_EQ(json["robot"]["wheel_diameter_left_m"], 0.1);
  EXPECT_EQ(RunOdocal(std::string(kSmallStudy) + " --robot=" + ShellQuote(dir) +
                      " --wheelbase_m=0.3")
                .exit_code,
            2);
  const CliResult missing =
      RunOdocal(std::string(kSmallStudy) + " --robot=/nonexistent/robot");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/robot"));
}

TEST(DesignTrackCli, BadFlagsAreUsageErrors) {
  for (const char* flags : {"--bogus=1",
                            "--sides_m=1,x",
                            "--sides_m=1,-2",
                            "--sides_m=2,2",
                            "--trials=0",
                            "--jobs=-1",  // 0: one per hardware thread.
                            "--methods=umbmark,magic",
                            "--methods=",
                            "--noise=gauss",
                            "--noise=linear:-0.1",
                            "--diameter_model=middle",
                            "--e_b=-1",
                            "--runs_per_direction=0",
                            "--validation_side_m=0",
                            "--trials=abc",
                            "extra_argument"}) {
    const CliResult result =
        RunOdocal(std::string("design-track --trials=2 ") + flags);
    EXPECT_EQ(result.exit_code, 2) << flags << "\n" << result.err;
    EXPECT_FALSE(result.err.empty()) << flags;
  }
}

TEST(DesignTrackCli, BadNoiseTableIsAnInputErrorNamingTheLine) {
  const std::string dir = MakeTempDir("design_table");
  const std::string path = dir + "/noise.csv";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dir + "/x") +
                      " --runs_per_direction=1")
                .exit_code,
            0);
  {
    std::FILE* file = std::fopen(path.c_str(), "w");
    ASSERT_NE(file, nullptr);
    std::fputs("side_m,std_m\n1,0.05\n2,lots\n", file);
    std::fclose(file);
  }
  const std::string json_path = dir + "/out.json";
  const CliResult result = RunOdocal(std::string(kSmallStudy) +
                                     " --noise=table:" + ShellQuote(path) +
                                     " --json=" + ShellQuote(json_path));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr(path + ":3: std_m"));
  EXPECT_FALSE(FileExists(json_path));
}

}  // namespace
}  // namespace odocal::testing
