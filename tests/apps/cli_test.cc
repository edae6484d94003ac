// Smoke tests of the odocal command through its real binary.
#include "test_util/cli.h"

#include "gtest/gtest.h"

namespace odocal::testing {
namespace {

TEST(Cli, HelpListsTheCommandsAndExitsZero) {
  const CliResult result = RunOdocal("help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("simulate"), std::string::npos) << result.out;
}

TEST(Cli, UnknownCommandIsAUsageError) {
  const CliResult result = RunOdocal("frobnicate");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("unknown command"), std::string::npos);
}

TEST(Cli, NoCommandIsAUsageError) { EXPECT_EQ(RunOdocal("").exit_code, 2); }

TEST(Cli, UnknownFlagIsAUsageError) {
  const CliResult result = RunOdocal("simulate --out=/tmp/x --bogus=1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--bogus"), std::string::npos) << result.err;
}

TEST(Cli, SimulateHelpListsEveryContractFlag) {
  const CliResult result = RunOdocal("simulate --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* flag : {"--out",
                           "--side_m",
                           "--runs_per_direction",
                           "--e_b",
                           "--e_d",
                           "--diameter_model",
                           "--wheel_diameter_m",
                           "--wheelbase_m",
                           "--counts_per_rev",
                           "--speed_mps",
                           "--dt_s",
                           "--slip_std",
                           "--endpoint_std_m",
                           "--seed",
                           "--yaw_std_rad"}) {
    EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
  }
}

TEST(Cli, SimulateWritesADatasetWithTruthAndNoise) {
  const std::string dir = MakeTempDir("sim") + "/out";
  const CliResult result =
      RunOdocal("simulate --out=" + ShellQuote(dir) +
                " --side_m=2 --runs_per_direction=3 --e_b=0.99 --e_d=1.01"
                " --endpoint_std_m=0.05 --yaw_std_rad=0.01 --seed=3");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string yaml = ReadFile(dir + "/dataset.yaml");
  // The numbers as given on the command line: the shortest that read back
  // (issue 29), not %.17g's 0.98999999999999999 and 0.050000000000000003.
  EXPECT_NE(yaml.find("truth: {E_b: 0.99, E_d: 1.01, diameter_model: avg}"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("position_std_m: 0.05\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("yaw_std_rad: 0.01\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("yaw_rad"), std::string::npos);
  EXPECT_NE(yaml.find("side_m: 2"), std::string::npos);
  EXPECT_TRUE(FileExists(dir + "/cw-03.csv"));
  EXPECT_TRUE(FileExists(dir + "/ccw-03.csv"));
  EXPECT_EQ(ReadFile(dir + "/ccw-01.csv")
                .rfind("t_s,left_ticks,right_ticks\n0,0,0\n", 0),
            0u);
}

TEST(Cli, SimulateWithoutYawStdWritesNoYaw) {
  const std::string dir = MakeTempDir("sim-noyaw") + "/out";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dir)).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/dataset.yaml").find("yaw_rad"), std::string::npos);
}

TEST(Cli, SimulateRejectsBadValues) {
  EXPECT_EQ(RunOdocal("simulate --out=/tmp/x --side_m=abc").exit_code, 2);
  EXPECT_EQ(
      RunOdocal("simulate --out=/tmp/x --diameter_model=middle").exit_code, 2);
  EXPECT_EQ(RunOdocal("simulate --out=/tmp/x --side_m=-1").exit_code, 2);
  EXPECT_EQ(RunOdocal("simulate").exit_code, 2);
}

}  // namespace
}  // namespace odocal::testing
