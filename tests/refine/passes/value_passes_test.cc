// The value passes (value_passes.cc) against the template.
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/refine/passes/indexed_passes.h"
#include "odocal/refine/passes/screen.h"
#include "test_util/increment_logs.h"

namespace odocal::internal {
namespace {

using testing::JitteredLog;
using testing::RandomLog;

// Both register widths (four lanes only where this CPU has AVX2; kWidest
// is two lanes again elsewhere).
class ValuePassWidths : public ::testing::TestWithParam<LaneWidth> {};

TEST_P(ValuePassWidths, PointsInLockstepEqualTheTemplate) {
  // 11 points: passes of 2 N points in lanes, the rest one by one.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(6);
  std::vector<IncrementsPtr> logs;
  for (int n : {400, 0, 650}) {
    std::vector<CountIncrement> log = JitteredLog(&rng);
    log.resize(size_t(n));
    logs.push_back(std::make_shared<const std::vector<CountIncrement>>(log));
  }
  std::vector<std::vector<double>> at;
  for (int p = 0; p < 11; ++p) {
    at.push_back({0.9 + 0.02 * p, 1.1 - 0.015 * p, 1.0 + 0.001 * p});
  }
  std::vector<const double*> points;
  for (const std::vector<double>& point : at) points.push_back(point.data());
  std::vector<Pose2T<double>> poses;
  IntegrateValuesAt(IndexLogs(logs), nominal, points, &poses, GetParam());
  ASSERT_EQ(poses.size(), points.size() * logs.size());
  for (size_t p = 0; p < points.size(); ++p) {
    for (size_t j = 0; j < logs.size(); ++j) {
      const Pose2T<double> value = IntegrateIncrements(
          *logs[j],
          WheelScalesFromErrors(nominal, at[p][0], at[p][1], at[p][2]));
      const Pose2T<double>& got = poses[p * logs.size() + j];
      EXPECT_EQ(got.x_m, value.x_m) << p << " " << j;
      EXPECT_EQ(got.y_m, value.y_m) << p << " " << j;
      EXPECT_EQ(got.yaw_rad, value.yaw_rad) << p << " " << j;
    }
  }
}

TEST_P(ValuePassWidths, PolynomialTablesStayWithinTheirBound) {
  // A jittered drive (half-turns within pi/4) and a random log (some
  // beyond: libm there), at 11 points: each end within PolynomialTrigBound
  // of the libm pass, and the same whether the points run in lanes or
  // alone.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(8);
  std::vector<IncrementsPtr> logs = {
      std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng)),
      std::make_shared<const std::vector<CountIncrement>>(
          RandomLog(600, &rng))};
  const IndexedLogs indexed = IndexLogs(logs);
  std::vector<std::vector<double>> at;
  for (int p = 0; p < 11; ++p) {
    at.push_back({0.85 + 0.03 * p, 1.08 - 0.015 * p, 0.97 + 0.005 * p});
  }
  std::vector<const double*> points;
  for (const std::vector<double>& point : at) points.push_back(point.data());
  std::vector<Pose2T<double>> exact, polynomial;
  IntegrateValuesAt(indexed, nominal, points, &exact, GetParam());
  IntegrateValuesAt(indexed,
                    nominal,
                    points,
                    &polynomial,
                    GetParam(),
                    Trigonometry::kPolynomial);
  for (size_t p = 0; p < points.size(); ++p) {
    const WheelScales<double> scales =
        WheelScalesFromErrors(nominal, at[p][0], at[p][1], at[p][2]);
    std::vector<Pose2T<double>> alone;
    IntegrateValuesAt(indexed,
                      nominal,
                      {points[p]},
                      &alone,
                      GetParam(),
                      Trigonometry::kPolynomial);
    for (size_t j = 0; j < logs.size(); ++j) {
      double abs_left = 0.0, abs_right = 0.0;
      for (const CountIncrement& inc : *logs[j]) {
        abs_left += std::abs(inc.left);
        abs_right += std::abs(inc.right);
      }
      const Pose2T<double>& a = exact[p * logs.size() + j];
      const Pose2T<double>& b = polynomial[p * logs.size() + j];
      EXPECT_LE(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m),
                PolynomialTrigBound(scales, abs_left, abs_right))
          << p << " " << j;
      // The heading is a sum of the counts' turns: no sin/cos in it.
      EXPECT_EQ(a.yaw_rad, b.yaw_rad) << p << " " << j;
      EXPECT_EQ(alone[j].x_m, b.x_m) << p << " " << j;
      EXPECT_EQ(alone[j].y_m, b.y_m) << p << " " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ValuePasses,
                         ValuePassWidths,
                         ::testing::Values(LaneWidth::kWidest,
                                           LaneWidth::kTwo));

}  // namespace
}  // namespace odocal::internal
