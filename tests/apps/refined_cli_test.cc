// `odocal calibrate` with the "refined" method, through the real binary.
#include <cmath>
#include <fstream>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

std::string Simulate(const std::string& tag, const std::string& flags) {
  const std::string dir = MakeTempDir(tag) + "/dataset";
  const CliResult result =
      RunOdocal("simulate --out=" + ShellQuote(dir) + " " + flags);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return dir;
}

nlohmann::json CalibrateJson(const std::string& dataset,
                             const std::string& flags,
                             CliResult* cli) {
  const std::string json_path = MakeTempDir("refined-json") + "/result.json";
  *cli = RunOdocal("calibrate " + ShellQuote(dataset) +
                   " --json=" + ShellQuote(json_path) + " " + flags);
  const std::string text = ReadFile(json_path);
  if (text.empty()) return nlohmann::json();
  return nlohmann::json::parse(text);
}

TEST(CalibrateRefined, ReportsTheContractFieldsAndRecoversTheTruth) {
  const std::string dataset = Simulate(
      "refined-square",
      "--e_b=0.99 --e_d=1.01 --side_m=4 --endpoint_std_m=0.293 --seed=4");
  CliResult cli;
  const nlohmann::json json = CalibrateJson(dataset, "", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  ASSERT_TRUE(json["estimates"].contains("refined")) << json.dump();
  const auto& refined = json["estimates"]["refined"];
  for (const char* key : {"E_b",
                          "E_d",
                          "E_b_std",
                          "E_d_std",
                          "covariance",
                          "final_cost",
                          "iterations",
                          "usable",
                          "ambiguous",
                          "wheelbase_m",
                          "wheel_diameter_left_m",
                          "wheel_diameter_right_m"}) {
    EXPECT_TRUE(refined.contains(key)) << key;
  }
  EXPECT_TRUE(refined["usable"].get<bool>());
  EXPECT_FALSE(refined["ambiguous"].get<bool>());
  ASSERT_EQ(refined["covariance"].size(), 2u);
  ASSERT_EQ(refined["covariance"][0].size(), 2u);
  const double e_b_std = refined["E_b_std"].get<double>();
  EXPECT_NEAR(
      refined["covariance"][0][0].get<double>(), e_b_std * e_b_std, 1e-12);
  // Within 4 std of the truth (a 1-in-15000 chance to fail if the std is
  // right; seeded, so deterministic).
  EXPECT_NEAR(refined["E_b"].get<double>(), 0.99, 4 * e_b_std);
  EXPECT_NEAR(
      refined["E_d"].get<double>(), 1.01, 4 * refined["E_d_std"].get<double>());
  EXPECT_FALSE(refined.contains("E_s"));  // A square does not observe it.
  // The table row with +- std.
  EXPECT_NE(cli.out.find("refined"), std::string::npos);
  EXPECT_NE(cli.out.find("E_b +- "), std::string::npos) << cli.out;
}

TEST(CalibrateRefined, TrajectoryDatasetsHoldTheScaleWhenNotObservable) {
  // One rest-to-rest segment per circular run: E_s is not observable apart
  // from E_b on this recording (|corr| > 0.99 and a std above 0.5 %,
  // docs/refinement.md), so it is held at 1 and not reported.
  CliResult cli;
  const nlohmann::json json = CalibrateJson(
      std::string(ODOCAL_DATASETS_DIR) + "/optiodom/circular/231220200121",
      "",
      &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto& estimates = json["estimates"];
  EXPECT_EQ(estimates.size(), 1u);  // refined is the method.
  const auto& refined = estimates["refined"];
  EXPECT_TRUE(!refined.contains("E_s") || refined["E_s"].is_null());
  EXPECT_FALSE(refined.contains("E_s_std"));
  EXPECT_EQ(refined["covariance"].size(), 2u);
  EXPECT_TRUE(refined["usable"].get<bool>());
}

TEST(CalibrateRefined, RejectsBadRefinementFlags) {
  const std::string dataset =
      Simulate("refined-flags", "--runs_per_direction=1");
  for (const char* flags : {"--loss=l1",
                            "--max_iterations=0",
                            "--e_d_min=1.2",
                            "--start=random",
                            "--segment_distance_m=-1",
                            "--v=-1"}) {
    const CliResult cli =
        RunOdocal("calibrate " + ShellQuote(dataset) + " " + flags);
    EXPECT_EQ(cli.exit_code, 2) << flags << "\n" << cli.err;
    const std::string name =
        std::string(flags).substr(0, std::string(flags).find('='));
    EXPECT_NE(cli.err.find(name), std::string::npos)
        << flags << ": " << cli.err;
  }
}

TEST(CalibrateRefined, HuberAndVerbosityFlagsAreHonoured) {
  const std::string dataset = Simulate(
      "refined-huber", "--e_b=0.99 --e_d=1.01 --endpoint_std_m=0.293 --seed=2");
  CliResult plain_cli, huber_cli;
  const auto plain = CalibrateJson(dataset, "--methods=refined", &plain_cli);
  const auto huber =
      CalibrateJson(dataset,
                    "--methods=refined --loss=huber --loss_scale_m=0.05 --v=1",
                    &huber_cli);
  ASSERT_EQ(plain_cli.exit_code, 0) << plain_cli.err;
  ASSERT_EQ(huber_cli.exit_code, 0) << huber_cli.err;
  // A different loss gives a different optimum (and a different cost).
  EXPECT_NE(plain["estimates"]["refined"]["final_cost"].get<double>(),
            huber["estimates"]["refined"]["final_cost"].get<double>());
  // --v=1: Ceres' per-iteration log on stderr.
  EXPECT_NE(huber_cli.err.find("iter"), std::string::npos) << huber_cli.err;
  EXPECT_EQ(plain_cli.err.find("tr_ratio"), std::string::npos) << plain_cli.err;
}

TEST(CalibrateRefined, AOneDirectionDatasetExitsWithEstimationFailure) {
  // Only CW runs: hand-written, runs without logs (commanded squares).
  const std::string dir = MakeTempDir("refined-cw-only");
  std::ofstream(dir + "/dataset.yaml")
      << "format: odocal/1\nname: cw-only\nrobot:\n  counts_per_rev: 10000\n"
         "  wheel_diameter_m: 0.150\n  wheelbase_m: 0.385\nexperiment:\n"
         "  type: umbmark\n  side_m: 2.0\nruns:\n"
         "  - id: cw-01\n    direction: cw\n    end: {x_m: 0.01, y_m: -0.02}\n"
         "  - id: cw-02\n    direction: cw\n    end: {x_m: 0.02, y_m: -0.01}\n";
  const CliResult cli =
      RunOdocal("calibrate " + ShellQuote(dir) + " --methods=refined");
  EXPECT_EQ(cli.exit_code, 4) << cli.err;
  EXPECT_NE(cli.err.find("only CW runs"), std::string::npos) << cli.err;
}

TEST(CalibrateRefined, WarnsAboutAmbiguousMinima) {
  // Issue 8's ambiguity case: 16 m, one run per direction, 4 m endpoint
  // noise (std known). Seed 3 is one of the flagged seeds of
  // RefineCalibrationGlobal.FlagsTwoMinimaThatTheNoiseCannotTellApart.
  const std::string dataset =
      Simulate("refined-ambiguous",
               "--side_m=16 --runs_per_direction=1 --e_b=0.99 --e_d=1.01 "
               "--endpoint_std_m=4 --seed=3");
  CliResult cli;
  const auto json = CalibrateJson(dataset, "--methods=refined", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto& refined = json["estimates"]["refined"];
  ASSERT_TRUE(refined["ambiguous"].get<bool>()) << refined.dump();
  EXPECT_TRUE(refined.contains("runner_up"));
  EXPECT_TRUE(refined["runner_up"].contains("E_b"));
  EXPECT_NE(cli.out.find("WARNING: refined is ambiguous"), std::string::npos)
      << cli.out;
}

}  // namespace
}  // namespace odocal::testing
