#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using testing::SimulateSquare;

// Significant digits of a decimal scalar ("0.0012340" -> 5: leading zeros
// do not count, trailing ones do).
int SignificantDigits(const std::string& text) {
  std::string digits;
  for (char c : text.substr(0, text.find_first_of("eE"))) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const size_t first = digits.find_first_not_of('0');
  return first == std::string::npos ? 0 : int(digits.size() - first);
}

// Half a unit in the last of 'digits' significant digits of 'value': the
// most a correctly rounded decimal can differ from it.
double HalfUnitInLastDigit(double value, int digits) {
  return 0.5 *
         std::pow(10.0, std::floor(std::log10(std::abs(value))) - (digits - 1));
}

std::set<std::string> Keys(const YAML::Node& map) {
  std::set<std::string> keys;
  for (const auto& entry : map) keys.insert(entry.first.as<std::string>());
  return keys;
}

// The parameter file of 'method' with default options; a failure fails the
// test (and gives "").
std::string Yaml(const CalibrationResult& result,
                 const std::string& method,
                 std::string* warning) {
  std::string yaml, error;
  EXPECT_TRUE(RosParamsYaml(result, method, &yaml, warning, &error)) << error;
  return yaml;
}

CalibrationResult CalibratedSquare() {
  CalibrationResult result;
  std::string error;
  EXPECT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error))
      << error;
  return result;
}

TEST(RosParamsYaml, CarriesTheAskedMethodsMultipliersWithSixToNineDigits) {
  const CalibrationResult result = CalibratedSquare();
  for (const std::string method : {"umbmark", "coupled", "refined"}) {
    SCOPED_TRACE(method);
    std::string warning = "stale";
    const std::string text = Yaml(result, method, &warning);
    EXPECT_EQ(warning, "");
    const YAML::Node params =
        YAML::Load(text)["diff_drive_controller"]["ros__parameters"];
    ASSERT_TRUE(params.IsMap()) << text;
    const MethodEstimate& estimate = *result.Find(method);
    // Avg model: D_L/D_a = 2/(E_d + 1), D_R/D_a = 2 E_d/(E_d + 1).
    const double expected[] = {estimate.e_b,
                               2.0 / (estimate.e_d + 1.0),
                               2.0 * estimate.e_d / (estimate.e_d + 1.0)};
    const char* names[] = {"wheel_separation_multiplier",
                           "left_wheel_radius_multiplier",
                           "right_wheel_radius_multiplier"};
    for (int i = 0; i < 3; ++i) {
      const std::string scalar = params[names[i]].Scalar();
      const int digits = SignificantDigits(scalar);
      EXPECT_GE(digits, 6) << names[i] << " = " << scalar;
      EXPECT_LE(digits, 9) << names[i] << " = " << scalar;
      EXPECT_NE(scalar.find('.'), std::string::npos) << scalar;  // A double.
      // Correctly rounded to its digits.
      EXPECT_NEAR(params[names[i]].as<double>(),
                  expected[i],
                  HalfUnitInLastDigit(expected[i], digits))
          << names[i] << " = " << scalar;
    }
    EXPECT_EQ(params["wheel_separation"].as<double>(), 0.385);
    EXPECT_EQ(params["wheel_radius"].as<double>(), 0.075);
    // The comment names the dataset and the method.
    EXPECT_NE(text.find("# dataset: sim\n"), std::string::npos) << text;
    EXPECT_NE(text.find("# method: " + method), std::string::npos) << text;
  }
  // Without a std (closed forms) 9 digits; the refinement of noise-free
  // runs has a std, and its comment states it.
  const std::string umbmark = Yaml(result, "umbmark", nullptr);
  EXPECT_EQ(SignificantDigits(
                YAML::Load(umbmark)["diff_drive_controller"]["ros__parameters"]
                                   ["left_wheel_radius_multiplier"]
                                       .Scalar()),
            9);
  EXPECT_NE(umbmark.find("closed form: no std"), std::string::npos);
  EXPECT_NE(Yaml(result, "refined", nullptr).find("E_b = "), std::string::npos);
  EXPECT_NE(Yaml(result, "umbmark", nullptr), Yaml(result, "coupled", nullptr));
}

// The comment's method line for 'method' with E_b, E_d (and the refined
// stds) replaced.
std::string MethodLine(CalibrationResult result,
                       const std::string& method,
                       double e_b,
                       double e_b_std,
                       double e_d,
                       double e_d_std) {
  for (MethodEstimate& estimate : result.estimates) {
    if (estimate.method != method) continue;
    estimate.e_b = e_b;
    estimate.e_d = e_d;
    if (estimate.refinement) {
      estimate.refinement->result.e_b_std = e_b_std;
      estimate.refinement->result.e_d_std = e_d_std;
    }
  }
  const std::string yaml = Yaml(result, method, nullptr);
  const size_t begin = yaml.find("# method: ");
  return begin == std::string::npos
             ? yaml
             : yaml.substr(begin, yaml.find('\n', begin) - begin);
}

// Issue 29: the comment gives E_b and E_d to the decimal of their std's
// second significant digit (the std is shown with two), at most 9
// significant digits (a std near 0), 9 without a std. Expected texts worked
// out by hand from those rules.
TEST(RosParamsYaml, TheCommentRoundsEbAndEdToTheDigitsTheirStdSupports) {
  const CalibrationResult result = CalibratedSquare();
  const std::string kStdNote =
      " (std: 1 sigma from the refinement's covariance)";
  // docs/methods.md's sim-noisy-2m values: std 5.1e-4 -> 5 decimals.
  EXPECT_EQ(MethodLine(result,
                       "refined",
                       1.0104783150734304,
                       0.00051,
                       0.9948074772193254,
                       0.00015),
            "# method: refined; E_b = 1.01048 +- 0.00051, E_d = 0.99481 +- "
            "0.00015" +
                kStdNote);
  // Noise-free runs: a std of rounding size; the floor of 9 digits.
  EXPECT_EQ(MethodLine(
                result, "refined", 0.9900000000000008, 6.1e-16, 1.006, 2.3e-15),
            "# method: refined; E_b = 0.990000000 +- 6.1e-16, E_d = "
            "1.00600000 +- 2.3e-15" +
                kStdNote);
  // 9.96e-4 is shown as 0.001 (two digits: 0.0010): 4 decimals, not 5; a
  // std above the value's unit leaves one decimal.
  EXPECT_EQ(MethodLine(result, "refined", 1.2345678, 0.000996, 0.97, 0.35),
            "# method: refined; E_b = 1.2346 +- 0.001, E_d = 0.97 +- 0.35" +
                kStdNote);
  EXPECT_EQ(MethodLine(result, "refined", 1.04, 3.5, 0.96, 12.0),
            "# method: refined; E_b = 1.0 +- 3.5, E_d = 1.0 +- 12" + kStdNote);
  // A closed form has no std: 9 significant digits.
  EXPECT_EQ(
      MethodLine(result, "umbmark", 0.9900000000000008, 0.0, 1.0123456789, 0.0),
      "# method: umbmark; E_b = 0.990000000, E_d = 1.01234568 (closed "
      "form: no std; see E_max,syst after in the result)");
}

TEST(RosParamsYaml, HasTheControllerManagerNestingOfRos2Control) {
  const CalibrationResult result = CalibratedSquare();
  RosParamsOptions options;
  options.controller_name = "base_controller";
  options.left_wheel_names = {"left_front_joint", "left_rear_joint"};
  options.right_wheel_names = {"right_front_joint", "right_rear_joint"};
  std::string yaml, warning, error;
  ASSERT_TRUE(
      RosParamsYaml(result, "umbmark", options, &yaml, &warning, &error))
      << error;
  const YAML::Node root = YAML::Load(yaml);
  EXPECT_EQ(Keys(root),
            (std::set<std::string>{"controller_manager", "base_controller"}));
  const YAML::Node manager = root["controller_manager"]["ros__parameters"];
  EXPECT_EQ(Keys(manager), std::set<std::string>{"base_controller"});
  EXPECT_EQ(manager["base_controller"]["type"].as<std::string>(),
            "diff_drive_controller/DiffDriveController");
  const YAML::Node params = root["base_controller"]["ros__parameters"];
  EXPECT_EQ(params["left_wheel_names"].as<std::vector<std::string>>(),
            options.left_wheel_names);
  EXPECT_EQ(params["right_wheel_names"].as<std::vector<std::string>>(),
            options.right_wheel_names);
  // Without joints: the names are left out and the comment says so.
  ASSERT_TRUE(RosParamsYaml(
      result, "umbmark", RosParamsOptions(), &yaml, &warning, &error));
  EXPECT_FALSE(YAML::Load(
      yaml)["diff_drive_controller"]["ros__parameters"]["left_wheel_names"]);
  EXPECT_NE(yaml.find("# left_wheel_names and right_wheel_names are not"),
            std::string::npos)
      << yaml;
}

TEST(RosParamsYaml, ANameWithLineBreaksOrQuotesAddsNoKey) {
  CalibrationResult result = CalibratedSquare();
  const std::set<std::string> kParams = {"wheel_separation",
                                         "wheel_radius",
                                         "wheel_separation_multiplier",
                                         "left_wheel_radius_multiplier",
                                         "right_wheel_radius_multiplier"};
  // LF, CR, CRLF, NEL, LS, PS (YAML 1.1 line breaks, as libyaml and thus
  // ros2 read them), a quote, and invalid UTF-8.
  for (const std::string& name : {std::string("x\nfoo: 1"),
                                  std::string("x\rfoo: 1"),
                                  std::string("x\r\nfoo: 1"),
                                  std::string("x\xc2\x85"
                                              "foo: 1"),
                                  std::string("x\xe2\x80\xa8"
                                              "foo: 1"),
                                  std::string("x\xe2\x80\xa9"
                                              "foo: 1"),
                                  std::string("x\"\n'foo': 1 #"),
                                  std::string("x\xff\xfe\nfoo: 1")}) {
    SCOPED_TRACE(name);
    result.dataset_name = name;
    const std::string yaml = Yaml(result, "umbmark", nullptr);
    const YAML::Node root = YAML::Load(yaml);
    EXPECT_EQ(
        Keys(root),
        (std::set<std::string>{"controller_manager", "diff_drive_controller"}))
        << yaml;
    EXPECT_EQ(Keys(root["diff_drive_controller"]),
              std::set<std::string>{"ros__parameters"});
    EXPECT_EQ(Keys(root["diff_drive_controller"]["ros__parameters"]), kParams)
        << yaml;
    // Every line is a comment or YAML of the emitter: no line starts with
    // the injected key.
    EXPECT_EQ(yaml.find("\nfoo"), std::string::npos) << yaml;
    EXPECT_EQ(yaml.find('\r'), std::string::npos) << yaml;
  }
}

TEST(RosParamsYaml, WarnsWhenAMultiplierLeavesHalfToOneAndAHalf) {
  CalibrationResult result;
  result.dataset_name = "hand";
  result.nominal.wheel_diameter_left_m = 0.1;
  result.nominal.wheel_diameter_right_m = 0.2;  // D_a = 0.15.
  result.nominal.wheelbase_m = 0.5;
  result.nominal.counts_per_rev = 1000.0;
  MethodEstimate estimate;
  estimate.method = "umbmark";
  estimate.e_b = 1.6;
  estimate.e_d = 1.0;
  estimate.corrected = result.nominal;
  estimate.corrected.wheelbase_m = 0.8;
  estimate.corrected.wheel_diameter_left_m = 0.15;
  estimate.corrected.wheel_diameter_right_m = 0.15;
  result.estimates.push_back(estimate);
  std::string warning;
  const YAML::Node params = YAML::Load(Yaml(
      result, "umbmark", &warning))["diff_drive_controller"]["ros__parameters"];
  EXPECT_NE(warning.find("wheel_separation_multiplier = 1.6"),
            std::string::npos)
      << warning;
  // wheel_radius = D_a/2 = 0.075; multipliers D_w/D_a = 1 (D_a = (0.1 +
  // 0.2)/2 is 0.15 only to the last bit, which 9 digits round away).
  EXPECT_DOUBLE_EQ(params["wheel_radius"].as<double>(), 0.075);
  EXPECT_EQ(params["left_wheel_radius_multiplier"].as<double>(), 1.0);
  EXPECT_EQ(params["wheel_separation_multiplier"].as<double>(), 1.6);

  result.estimates[0].e_b = 1.5;  // On the boundary: inside.
  result.estimates[0].corrected.wheel_diameter_left_m = 0.06;  // 0.4 D_a.
  Yaml(result, "umbmark", &warning);
  EXPECT_EQ(warning.find("wheel_separation_multiplier"), std::string::npos);
  EXPECT_NE(warning.find("left_wheel_radius_multiplier = 0.400000000 "),
            std::string::npos)
      << warning;
  std::string yaml = "old", error;
  EXPECT_FALSE(RosParamsYaml(result, "coupled", &yaml, &warning, &error));
  EXPECT_EQ(warning, "");
  EXPECT_NE(error.find("coupled"), std::string::npos) << error;
  EXPECT_EQ(yaml, "old");
}

TEST(RosParamsYaml, RefusesBadOptionsUnusableMethodsAndAnUnsetRobot) {
  const CalibrationResult result = CalibratedSquare();
  std::string yaml = "old", error;
  RosParamsOptions options;
  options.controller_name = "2nd controller";
  EXPECT_FALSE(
      RosParamsYaml(result, "umbmark", options, &yaml, nullptr, &error));
  EXPECT_NE(error.find("controller name"), std::string::npos) << error;
  options = RosParamsOptions();
  options.left_wheel_names = {"left"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("1 left but 0 right"), std::string::npos) << error;
  options.right_wheel_names = {"right\nfoo: 1"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("control character"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  options.right_wheel_names = {"right wheel \"joint\""};  // Quoted by YAML.
  EXPECT_TRUE(options.IsValid(nullptr));
  EXPECT_TRUE(
      RosParamsYaml(result, "umbmark", options, &yaml, nullptr, nullptr));
  EXPECT_EQ(YAML::Load(yaml)["diff_drive_controller"]["ros__parameters"]
                            ["right_wheel_names"][0]
                                .as<std::string>(),
            "right wheel \"joint\"");

  CalibrationResult unusable = result;
  unusable.estimates[0].usable = false;
  unusable.estimates[0].reason = "degenerate";
  EXPECT_FALSE(RosParamsYaml(unusable,
                             unusable.estimates[0].method,
                             RosParamsOptions(),
                             &yaml,
                             nullptr,
                             &error));
  EXPECT_NE(error.find("not usable: degenerate"), std::string::npos) << error;
  CalibrationResult unset = result;
  unset.nominal = PaperRobot();
  unset.nominal.wheelbase_m = 0.0;
  EXPECT_FALSE(RosParamsYaml(
      unset, "umbmark", RosParamsOptions(), &yaml, nullptr, &error));
  EXPECT_DEATH(
      RosParamsYaml(
          result, "umbmark", RosParamsOptions(), nullptr, nullptr, nullptr),
      "null yaml");
}

}  // namespace
}  // namespace odocal
