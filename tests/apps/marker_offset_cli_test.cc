// `odocal calibrate --estimate_sensor_mount` through the real binary, on the
// bundled OptiOdom recordings (docs/refinement.md, "Marker offset").
#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

std::string Recording(const std::string& path) {
  return std::string(ODOCAL_DATASETS_DIR) + "/optiodom/" + path;
}

nlohmann::json Refined(const std::string& dataset,
                       const std::string& flags,
                       CliResult* cli) {
  const std::string json_path = MakeTempDir("marker-json") + "/result.json";
  *cli = RunOdocal("calibrate " + ShellQuote(dataset) +
                   " --methods=refined --json=" + ShellQuote(json_path) + " " +
                   flags);
  const std::string text = ReadFile(json_path);
  if (text.empty()) return nlohmann::json();
  return nlohmann::json::parse(text)["estimates"]["refined"];
}

TEST(CalibrateMarkerOffset, ReportsTheOffsetWithItsStdAndCovariance) {
  CliResult cli;
  const nlohmann::json refined = Refined(
      Recording("circular/250620202104"), "--estimate_sensor_mount", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  ASSERT_TRUE(refined["sensor_mount_estimated"].get<bool>()) << refined;
  const nlohmann::json& offset = refined["sensor_mount"];
  ASSERT_EQ(offset["covariance"].size(), 3u);
  const char* keys[3] = {"x_m", "y_m", "yaw_rad"};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(offset.contains(keys[i])) << keys[i];
    // The std is the root of the covariance's diagonal (printed to 17
    // digits: equal to 1e-12 relative).
    const double std = offset[std::string(keys[i]) + "_std"].get<double>();
    EXPECT_NEAR(
        std * std, offset["covariance"][i][i].get<double>(), 1e-12 * std * std);
  }
  EXPECT_NE(cli.out.find("sensor mount x ="), std::string::npos) << cli.out;
}

TEST(CalibrateMarkerOffset, SaysWhyItIsHeldAndIsAbsentWithoutTheFlag) {
  CliResult cli;
  // One run: 3 residuals cannot estimate 2 errors and 3 offset parameters.
  const nlohmann::json held =
      Refined(Recording("free/020120212354"), "--estimate_sensor_mount", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_FALSE(held["sensor_mount_estimated"].get<bool>());
  EXPECT_TRUE(held["sensor_mount"].is_null());
  EXPECT_NE(held["sensor_mount_reason"].get<std::string>().find("held at 0"),
            std::string::npos);
  const nlohmann::json plain =
      Refined(Recording("circular/250620202104"), "", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_FALSE(plain.contains("sensor_mount"));
  EXPECT_FALSE(plain.contains("sensor_mount_estimated"));
}

}  // namespace
}  // namespace odocal::testing
