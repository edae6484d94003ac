// Tests of the endpoint noise models (src/odocal/design/noise_model.cc).
#include <cmath>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/track_design.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

TEST(NoiseModel, PaperInterpolatesTableOneAndScalesOutside) {
  const NoiseModel paper = PaperNoiseModel();
  constexpr double kExact = 1e-15;  // Table values and a linear blend.
  EXPECT_NEAR(paper.EndpointStdM(1.0), 0.057, kExact);
  EXPECT_NEAR(paper.EndpointStdM(3.0), 0.229, kExact);
  EXPECT_NEAR(paper.EndpointStdM(1.5), 0.5 * (0.057 + 0.122), kExact);
  EXPECT_NEAR(paper.EndpointStdM(3.25), 0.229 + 0.25 * (0.293 - 0.229), kExact);
  EXPECT_NEAR(paper.EndpointStdM(0.5), 0.0285, kExact);
  EXPECT_NEAR(paper.EndpointStdM(16.0), 0.293 * 4.0, 1e-14);
}

TEST(NoiseModel, DefaultIsThePaperModelEvenWithoutItsTable) {
  const NoiseModel model;  // type kPaper, table empty.
  EXPECT_TRUE(model.IsValid(nullptr));
  EXPECT_DOUBLE_EQ(model.EndpointStdM(2.0), 0.122);
}

TEST(NoiseModel, TableWithoutPointsIsInvalidAndGivesNaN) {
  NoiseModel model;
  model.type = NoiseModel::Type::kTable;
  std::string error;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("no points"));
  EXPECT_FALSE(model.IsValid(nullptr));
  EXPECT_TRUE(std::isnan(model.EndpointStdM(1.0)));
  model.table = {{2.0, 0.1}, {1.0, 0.2}};
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("increasing"));
  model.table = {{1.0, -0.1}};
  EXPECT_FALSE(model.IsValid(&error));
}

TEST(NoiseModel, LinearNeedsAFiniteNonNegativeSlope) {
  NoiseModel model;
  model.type = NoiseModel::Type::kLinear;
  model.std_per_m = -0.01;
  EXPECT_FALSE(model.IsValid(nullptr));
  model.std_per_m = INFINITY;
  EXPECT_FALSE(model.IsValid(nullptr));
  model.std_per_m = 0.0;
  EXPECT_TRUE(model.IsValid(nullptr));
}

TEST(ParseNoiseModel, ParsesLinearAndTableSpecs) {
  NoiseModel model;
  std::string error;
  ASSERT_TRUE(ParseNoiseModel("linear:0.03", &model, &error)) << error;
  EXPECT_DOUBLE_EQ(model.EndpointStdM(2.0), 0.06);
  EXPECT_EQ(model.spec, "linear:0.03");
  EXPECT_FALSE(ParseNoiseModel("linear:-1", &model, &error));
  EXPECT_FALSE(ParseNoiseModel("linear:abc", &model, &error));
  EXPECT_FALSE(ParseNoiseModel("gauss", &model, &error));
  EXPECT_THAT(error, HasSubstr("gauss"));
  EXPECT_FALSE(ParseNoiseModel("table:", &model, nullptr));

  const std::string dir = testing::MakeTempDir("noise_table");
  const std::string path = dir + "/noise.csv";
  std::ofstream(path) << "# my robot\nside_m,std_m\n1,0.01\n\n3,0.05\n";
  ASSERT_TRUE(ParseNoiseModel("table:" + path, &model, &error)) << error;
  EXPECT_DOUBLE_EQ(model.EndpointStdM(2.0), 0.03);
  EXPECT_DOUBLE_EQ(model.EndpointStdM(0.5), 0.005);
  EXPECT_DOUBLE_EQ(model.EndpointStdM(6.0), 0.1);

  std::ofstream(path) << "side_m,std_m\n1,0.01\n2,x\n";
  EXPECT_FALSE(ParseNoiseModel("table:" + path, &model, &error));
  EXPECT_THAT(error, HasSubstr(path + ":3: std_m"));
  std::ofstream(path) << "side_m,std_m\n2,0.01\n1,0.02\n";
  EXPECT_FALSE(ParseNoiseModel("table:" + path, &model, &error));
  EXPECT_THAT(error, HasSubstr(path + ":3: side_m"));
  std::ofstream(path) << "side_m,std_m\n";
  EXPECT_FALSE(ParseNoiseModel("table:" + path, &model, &error));
  EXPECT_THAT(error, HasSubstr("no rows"));
  EXPECT_FALSE(
      ParseNoiseModel("table:" + dir + "/missing.csv", &model, &error));
  EXPECT_THAT(error, HasSubstr("missing.csv"));
}

}  // namespace
}  // namespace odocal
