// The refinement options table and its setter (refinement_options.h): the
// rules the CLI and Python share, checked against values derived by hand.
#include <cmath>
#include <limits>
#include <string>

#include "gtest/gtest.h"
#include "odocal/refinement_options.h"

namespace odocal {
namespace {

TEST(RefinementOptionTable, NamesEveryOptionOnceInTheFrontEndsOrder) {
  const std::vector<RefinementOptionInfo>& table = RefinementOptionTable();
  const std::vector<std::string>& names = RefinementOptionNames();
  ASSERT_EQ(table.size(), names.size());
  for (size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(table[i].name, names[i]);
    EXPECT_NE(std::string(table[i].help), "");
  }
}

TEST(SetRefinementOption, ParsesEachKindAndOwnsTheUnlimitedRule) {
  RefinementOptions options;
  std::string error;
  ASSERT_TRUE(SetRefinementOption("loss", "cauchy", &options, &error));
  EXPECT_EQ(options.loss, LossType::kCauchy);
  ASSERT_TRUE(SetRefinementOption("start", "given", &options, &error));
  EXPECT_EQ(options.start_strategy, StartStrategy::kGiven);
  ASSERT_TRUE(SetRefinementOption("max_iterations", "7", &options, &error));
  EXPECT_EQ(options.max_iterations, 7);
  ASSERT_TRUE(SetRefinementOption("e_b_max", "1.5", &options, &error));
  EXPECT_EQ(options.box.e_b_max, 1.5);
  ASSERT_TRUE(
      SetRefinementOption("estimate_sensor_mount", "false", &options, &error));
  EXPECT_FALSE(options.estimate_sensor_mount);
  // 0 means unlimited: one segment per run, no turn limit.
  ASSERT_TRUE(
      SetRefinementOption("segment_distance_m", "2.5", &options, &error));
  EXPECT_EQ(options.segmentation.max_distance_m, 2.5);
  ASSERT_TRUE(SetRefinementOption("segment_distance_m", "0", &options, &error));
  EXPECT_TRUE(std::isinf(options.segmentation.max_distance_m));
  ASSERT_TRUE(SetRefinementOption("segment_turn_rad", "0", &options, &error));
  EXPECT_TRUE(std::isinf(options.segmentation.max_turn_rad));
  EXPECT_EQ(RefinementOptionValue(options, "segment_turn_rad"), "0");
  EXPECT_EQ(RefinementOptionValue(options, "e_b_max"), "1.5");
  EXPECT_EQ(RefinementOptionValue(options, "loss"), "cauchy");
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

TEST(SetRefinementOption, RefusesNanInfinitiesAndValuesOutOfRange) {
  const struct {
    const char* name;
    const char* text;
    const char* message;
  } cases[] = {
      {"loss_scale_m", "nan", "loss_scale_m: expected a finite number"},
      {"e_b_min", "inf", "e_b_min: expected a finite number"},
      {"e_b_min", "-0.5", "e_b_min: must be > 0"},
      {"segment_distance_m", "-1", "segment_distance_m: must be >= 0"},
      {"segment_turn_rad", "1e999", "segment_turn_rad: expected a finite"},
      {"max_iterations", "0", "max_iterations: expected a whole number"},
      {"max_iterations", "2.5", "max_iterations: expected a whole number"},
      {"max_iterations", "100001", "max_iterations: expected a whole number"},
      {"loss", "l2", "loss: expected none, huber or cauchy, got \"l2\""},
      {"estimate_sensor_mount", "1", "expected true or false"},
      {"tolerance", "1", "tolerance: unknown refinement option"},
  };
  for (const auto& c : cases) {
    RefinementOptions options;
    std::string error;
    EXPECT_FALSE(SetRefinementOption(c.name, c.text, &options, &error))
        << c.name << "=" << c.text;
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
  }
}

TEST(RefinementOptions, IsValidNamesTheOptionOfACrossedBox) {
  RefinementOptions options;
  options.box.e_d_min = 1.2;  // Above e_d_max = 1.1.
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error.rfind("e_d_min: ", 0), 0u) << error;
  EXPECT_NE(error.find("e_d_max"), std::string::npos) << error;
}

TEST(RefinementOptionValue, GivesTheDefaultsTheFrontEndsStartFrom) {
  const RefinementOptions defaults;
  for (const RefinementOptionInfo& info : RefinementOptionTable()) {
    RefinementOptions copy;
    std::string error;
    // Setting each option to its own value text changes nothing.
    ASSERT_TRUE(SetRefinementOption(
        info.name, RefinementOptionValue(defaults, info.name), &copy, &error))
        << info.name << ": " << error;
    EXPECT_EQ(RefinementOptionValue(copy, info.name),
              RefinementOptionValue(defaults, info.name));
  }
  EXPECT_EQ(RefinementOptionValue(defaults, "e_b_min"), "0.8");
  EXPECT_EQ(RefinementOptionValue(defaults, "segment_distance_m"), "0");
}

}  // namespace
}  // namespace odocal
