// The sensor mount and clock offset of `odocal calibrate` through the real
// binary, on the bundled OptiOdom recordings (docs/refinement.md, "Sensor
// mount and clock").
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

TEST(CalibrateSensorMount, ReportsTheMountAndClockWithTheirStds) {
  // The free recording never rests: its windows determine the mount and the
  // clock offset (docs/refinement.md, "Sensor mount and clock").
  CliResult cli;
  const nlohmann::json refined =
      Refined(Recording("free/020120212354"), "", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  ASSERT_TRUE(refined["sensor_mount"].is_object()) << refined;
  const nlohmann::json& mount = refined["sensor_mount"];
  ASSERT_EQ(mount["covariance"].size(), 3u);
  const char* keys[3] = {"x_m", "y_m", "yaw_rad"};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(mount.contains(keys[i])) << keys[i];
    // The std is the root of the covariance's diagonal (printed to 17
    // digits: equal to 1e-12 relative).
    const double std = mount[std::string(keys[i]) + "_std"].get<double>();
    EXPECT_NEAR(
        std * std, mount["covariance"][i][i].get<double>(), 1e-12 * std * std);
  }
  ASSERT_TRUE(refined.contains("clock_offset_s_std")) << refined;
  EXPECT_GT(refined["clock_offset_s_std"].get<double>(), 0.0);
  EXPECT_NE(cli.out.find("sensor mount x ="), std::string::npos) << cli.out;
  EXPECT_NE(cli.out.find("clock offset ="), std::string::npos) << cli.out;
}

TEST(CalibrateSensorMount, SaysWhyItIsHeldAndIsAbsentForSquares) {
  CliResult cli;
  // Rest-to-rest circles: the identity is not rejected.
  const nlohmann::json held =
      Refined(Recording("circular/231220200121"), "", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_TRUE(held["sensor_mount"].is_null());
  EXPECT_NE(held["sensor_mount_reason"].get<std::string>().find(
                "held at the identity"),
            std::string::npos)
      << held["sensor_mount_reason"];
  const nlohmann::json off = Refined(Recording("free/020120212354"),
                                     "--noestimate_sensor_mount "
                                     "--max_clock_offset_s=0",
                                     &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_TRUE(off["sensor_mount"].is_null());
  EXPECT_NE(off["sensor_mount_reason"].get<std::string>().find("not estimated"),
            std::string::npos);
  EXPECT_EQ(off["clock_offset_s"].get<double>(), 0.0);
  EXPECT_NE(off["clock_offset_reason"].get<std::string>().find("not estimated"),
            std::string::npos);
  // UMBmark squares: end poses, no mount or clock to report.
  const nlohmann::json square =
      Refined(Recording("square/230620202042"), "", &cli);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_FALSE(square.contains("sensor_mount"));
  EXPECT_FALSE(square.contains("clock_offset_s"));
}

}  // namespace
}  // namespace odocal::testing
