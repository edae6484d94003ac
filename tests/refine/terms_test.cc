#include "odocal/refine/terms.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "odocal/simulation.h"

namespace odocal::internal {
namespace {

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
