#include "odocal/refine/terms.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "odocal/simulation.h"

namespace odocal::internal {
namespace {

constexpr double kExactTolerance = 1e-12;

TEST(RelativePose, ExpressesTheMotionInTheStartFrame) {
  // b0 at (1, 2) heading +y; b1 at (1, 3) heading -x: one metre forward,
  // then a left turn of pi/2.
  const Pose2 motion = RelativePose({1.0, 2.0, M_PI / 2}, {1.0, 3.0, M_PI});
  EXPECT_NEAR(motion.x_m, 1.0, kExactTolerance);
  EXPECT_NEAR(motion.y_m, 0.0, kExactTolerance);
  EXPECT_NEAR(motion.yaw_rad, M_PI / 2, kExactTolerance);
  // Wrapping: from yaw 3 to yaw -3 is a turn of 2 pi - 6.
  EXPECT_NEAR(RelativePose({0, 0, 3.0}, {0, 0, -3.0}).yaw_rad,
              2 * M_PI - 6.0,
              kExactTolerance);
}

TEST(BuildTerms, OneEndTermPerRunAndIdenticalLogsShared) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.runs_per_direction = 3;  // Noise-free: 3 identical logs each way.
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  EXPECT_EQ(terms.end_terms.size(), 6u);
  EXPECT_EQ(terms.num_cw, 3);
  EXPECT_EQ(terms.num_ccw, 3);
  EXPECT_LE(terms.logs.size(), 2u);
  EXPECT_TRUE(terms.segments.empty());
  EXPECT_EQ(NumResiduals(terms), int(RowGroups(terms).size()));
  EXPECT_EQ(StructuralDeficiency(dataset, terms), "");
}

TEST(BuildTerms, RejectsARunWithoutAMeasuredEnd) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  Dataset dataset;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, nullptr));
  dataset.runs[0].has_end = false;
  Terms terms;
  EXPECT_FALSE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  std::string error;
  Terms again;
  EXPECT_FALSE(BuildTerms(dataset, SegmentationOptions(), {}, &again, &error));
  EXPECT_NE(error.find("no measured end pose"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal::internal
