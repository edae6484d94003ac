// Relative-motions datasets through Calibrate and the result JSON: the
// refinement is the one supported method, and its record carries the mount,
// the gyro bias, the closed-form start, and nulls with reasons where the
// motions do not observe a parameter (CONTRACT, "Relative motions").
#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/methods.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

using Json = nlohmann::json;

MotionSimulationOptions Session() {
  MotionSimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {1.02, 1.01, 0.98};
  options.sensor_mount = {0.1, -0.05, 1.2};
  options.intervals_per_run = 500;
  options.outlier_fraction = 0.03;
  return options;
}

Json CalibrateToJson(const MotionSimulationOptions& options, bool* usable) {
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateRelativeMotions(options, &dataset, &error)) << error;
  EXPECT_EQ(SupportedMethods(dataset), std::vector<std::string>{"refined"});
  CalibrationResult result;
  EXPECT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  *usable = result.IsUsable();
  return Json::parse(ResultToJson(result));
}

TEST(RelativeMotionsResult, MountScaleAndAbsoluteGeometry) {
  bool usable = false;
  const Json json = CalibrateToJson(Session(), &usable);
  ASSERT_TRUE(usable) << json.dump(2);
  EXPECT_EQ(json["experiment"], "relative_motions");
  const Json& r = json["estimates"]["refined"];
  ASSERT_TRUE(r["sensor_mount"].is_object()) << r.dump(2);
  EXPECT_NEAR(r["sensor_mount"]["yaw_rad"].get<double>(),
              1.2,
              3.0 * r["sensor_mount"]["yaw_rad_std"].get<double>());
  ASSERT_TRUE(r["E_s"].is_number());
  EXPECT_TRUE(r["E_s_observable"].get<bool>());
  // The absolute geometry of the corrected robot: b = E_b b_n, and the
  // wheels' mean diameter E_s D_n (avg model).
  EXPECT_NEAR(
      r["wheelbase_m"].get<double>(), 0.385 * r["E_b"].get<double>(), 1e-12);
  EXPECT_NEAR(0.5 * (r["wheel_diameter_left_m"].get<double>() +
                     r["wheel_diameter_right_m"].get<double>()),
              0.150 * r["E_s"].get<double>(),
              1e-12);
  EXPECT_TRUE(r["closed_form"]["sensor_mount"].is_object()) << r.dump(2);
  EXPECT_GT(r["num_outliers"].get<int>(), 0);
  EXPECT_EQ(r["num_intervals"].get<int>(), 500);
}

TEST(RelativeMotionsResult, GyroBiasAndNullMount) {
  MotionSimulationOptions options = Session();
  options.yaw_only = true;
  options.gyro_bias_rad_s = -0.003;
  bool usable = false;
  const Json json = CalibrateToJson(options, &usable);
  ASSERT_TRUE(usable) << json.dump(2);
  const Json& r = json["estimates"]["refined"];
  EXPECT_TRUE(r["E_s"].is_null());
  EXPECT_FALSE(r["E_s_observable"].get<bool>());
  EXPECT_TRUE(r["sensor_mount"].is_null());
  EXPECT_TRUE(r["sensor_mount_reason"].is_string());
  EXPECT_TRUE(r["wheelbase_m"].is_null());
  ASSERT_TRUE(r["gyro_bias_rad_s"].is_number()) << r.dump(2);
  EXPECT_NEAR(r["gyro_bias_rad_s"].get<double>(),
              -0.003,
              3.0 * r["gyro_bias_rad_s_std"].get<double>());
}

TEST(RelativeMotionsResult, TurnsOnlyNullsWithReasons) {
  MotionSimulationOptions options = Session();
  options.path = MotionPath::kTurnsOnly;
  bool usable = true;
  const Json json = CalibrateToJson(options, &usable);
  EXPECT_FALSE(usable) << "E_d is not observed: no ros2_control file";
  const Json& r = json["estimates"]["refined"];
  EXPECT_TRUE(r["E_s"].is_null());
  EXPECT_TRUE(r["E_d"].is_null());
  EXPECT_TRUE(r["E_d_reason"].is_string());
  EXPECT_TRUE(r["E_b"].is_number());
  EXPECT_TRUE(r["sensor_mount"].is_null());
  EXPECT_TRUE(r["closed_form"].is_null());
  EXPECT_TRUE(r["closed_form_reason"].is_string());
}

// Too few intervals: not usable, what `calibrate` exits 4 on.
TEST(RelativeMotionsResult, TooFewIntervalsIsNotUsable) {
  MotionSimulationOptions options = Session();
  options.intervals_per_run = 10;
  bool usable = true;
  const Json json = CalibrateToJson(options, &usable);
  EXPECT_FALSE(usable);
  EXPECT_FALSE(json["estimates"]["refined"]["usable"].get<bool>());
}

}  // namespace
}  // namespace odocal
