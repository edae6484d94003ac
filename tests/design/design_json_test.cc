// Tests of the design JSON (src/odocal/design/design_json.cc): a result built
// by hand is written and parsed back.
#include <string>

#include "design/hand_made_result.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/track_design.h"
#include "odocal/version.h"

namespace odocal {
namespace {

using testing::HandMadeResult;

TEST(DesignResultToJson, WritesEveryFieldOfTheFormat) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.seed = 42;
  options.slip_std = 0.001;
  const nlohmann::json json =
      nlohmann::json::parse(DesignResultToJson(HandMadeResult(), options));
  EXPECT_EQ(json["format"], "odocal-design/1");
  EXPECT_EQ(json["trials"], 4);
  EXPECT_EQ(json["robot"]["wheelbase_m"], options.robot.wheelbase_m);
  EXPECT_EQ(json["truth"]["E_b"], 0.96);
  EXPECT_EQ(json["truth"]["E_d"], 0.98);
  EXPECT_EQ(json["diameter_model"], "avg");
  EXPECT_EQ(json["noise"], "paper");
  EXPECT_EQ(json["seed"], 42);
  EXPECT_EQ(json["slip_std"], 0.001);
  EXPECT_EQ(json["validation_side_m"], 4.0);
  EXPECT_EQ(json["methods"], nlohmann::json({"umbmark", "refined"}));
  EXPECT_EQ(json["uncalibrated"]["validation_error_m"], 0.375);
  EXPECT_EQ(json["uncalibrated"]["validation_error_cw_m"], 0.5);
  ASSERT_EQ(json["sides"].size(), 1u);
  const nlohmann::json& side = json["sides"][0];
  EXPECT_EQ(side["side_m"], 2.0);
  EXPECT_EQ(side["endpoint_std_m"], 0.122);
  EXPECT_EQ(side["crlb"]["E_b_std"], 1e-3);
  EXPECT_EQ(side["crlb"]["E_d_std"], 2e-3);
  const nlohmann::json& umbmark = side["methods"]["umbmark"];
  EXPECT_EQ(umbmark["E_b_rmse"], 0.01);
  EXPECT_EQ(umbmark["E_d_bias"], 0.002);
  EXPECT_EQ(umbmark["validation_error_ccw_m"], 0.4);
  EXPECT_EQ(umbmark["failures"], 1);
  EXPECT_EQ(umbmark["first_failure"], "umbmark: degenerate");
  EXPECT_EQ(json["recommended"]["umbmark"], 2.0);
  EXPECT_FALSE(json["recommended"].contains("refined"));
}

TEST(DesignResultToJson, MethodWithoutStatsHasNullNumbers) {
  const nlohmann::json json = nlohmann::json::parse(
      DesignResultToJson(HandMadeResult(), DesignOptions()));
  const nlohmann::json& refined = json["sides"][0]["methods"]["refined"];
  for (const char* key : {"E_b_rmse",
                          "E_d_rmse",
                          "E_b_bias",
                          "E_d_bias",
                          "validation_error_m",
                          "validation_error_cw_m",
                          "validation_error_ccw_m"}) {
    EXPECT_TRUE(refined[key].is_null()) << key;
  }
  EXPECT_EQ(refined["failures"], 4);
}

TEST(DesignResultToJson, KeepsTheKeyOrderAndHasNoTrailingNewline) {
  const std::string text =
      DesignResultToJson(HandMadeResult(), DesignOptions());
  EXPECT_EQ(
      text.rfind(
          "{\n  \"format\": \"odocal-design/1\",\n  \"odocal_version\": \"" +
              std::string(kVersion) + "\",\n  \"trials\"",
          0),
      0u);
  EXPECT_LT(text.find("\"uncalibrated\""), text.find("\"sides\""));
  EXPECT_LT(text.find("\"sides\""), text.find("\"recommended\""));
  EXPECT_NE(text.back(), '\n');
}

TEST(DesignResultToJson, ReplacesInvalidUtf8InsteadOfThrowing) {
  DesignResult result = HandMadeResult();
  result.sides[0].methods[0].first_failure = "bad \xff byte";
  const std::string text = DesignResultToJson(result, DesignOptions());
  nlohmann::json parsed;  // Used: parse's result may not be discarded.
  EXPECT_NO_THROW(parsed = nlohmann::json::parse(text));
  EXPECT_TRUE(parsed.is_object());
}

}  // namespace
}  // namespace odocal
