#include "odocal/refine/segmentation.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

constexpr double kDt_s = 0.05;  // 20 Hz ground truth.
constexpr double kSpeed_m_per_s = 0.5;

// Straight legs along x at kSpeed_m_per_s, each followed by 'stop_s' at rest.
// 'rest' collects, per stop, the [first, last] sample times at rest.
std::vector<TrajectorySample> Legs(
    const std::vector<double>& legs_m,
    double stop_s,
    std::vector<std::pair<double, double>>* rest) {
  std::vector<TrajectorySample> gt = {{0.0, {0.0, 0.0, 0.0}}};
  for (double leg_m : legs_m) {
    const int moving = int(std::lround(leg_m / (kSpeed_m_per_s * kDt_s)));
    for (int k = 0; k < moving; ++k) {
      const TrajectorySample& last = gt.back();
      gt.push_back({last.t_s + kDt_s,
                    {last.T_w_b.x_m + kSpeed_m_per_s * kDt_s, 0.0, 0.0}});
    }
    const double rest_start_s = gt.back().t_s;
    for (int k = 0; k < int(std::lround(stop_s / kDt_s)); ++k) {
      gt.push_back({gt.back().t_s + kDt_s, gt.back().T_w_b});
    }
    rest->push_back({rest_start_s, gt.back().t_s});
  }
  return gt;
}

double Distance_m(const std::vector<TrajectorySample>& gt,
                  std::pair<size_t, size_t> segment) {
  return gt[segment.second].T_w_b.x_m - gt[segment.first].T_w_b.x_m;
}

TEST(SegmentBounds, DefaultIsOneSegmentPerRunFromFirstToLastSample) {
  std::vector<std::pair<double, double>> rest;
  const auto gt = Legs({2.0, 2.0, 2.0}, 1.0, &rest);
  const auto bounds = SegmentBounds(gt, SegmentationOptions());
  ASSERT_EQ(bounds.size(), 1u);
  EXPECT_EQ(bounds[0].first, 0u);
  EXPECT_EQ(bounds[0].second, gt.size() - 1);
}

TEST(SegmentBounds, ADistanceLimitEndsSegmentsAtRestNotInMotion) {
  // Limit 1.8 m: reached 0.2 m before each stop, which lies within the
  // look-ahead of 1.8 / 4 = 0.45 m. Every boundary must fall in a stop.
  std::vector<std::pair<double, double>> rest;
  const auto gt = Legs({2.0, 2.0, 2.0}, 1.0, &rest);
  SegmentationOptions options;
  options.max_distance_m = 1.8;
  const auto bounds = SegmentBounds(gt, options);
  ASSERT_EQ(bounds.size(), 3u);
  for (size_t s = 0; s + 1 < bounds.size(); ++s) {
    const double t_s = gt[bounds[s].second].t_s;
    EXPECT_GE(t_s, rest[s].first) << "segment " << s;
    EXPECT_LE(t_s, rest[s].second) << "segment " << s;
    EXPECT_EQ(bounds[s].second, bounds[s + 1].first);  // Consecutive.
  }
  EXPECT_EQ(bounds.back().second, gt.size() - 1);
  for (const auto& segment : bounds) {
    EXPECT_NEAR(Distance_m(gt, segment), 2.0, 1e-9);
  }
}

TEST(SegmentBounds, AShortTailJoinsTheSegmentBeforeIt) {
  // Legs of 2, 2 and 0.5 m with a 2 m limit: the 0.5 m tail (< 1 m, half
  // the limit) joins the second segment.
  std::vector<std::pair<double, double>> rest;
  const auto gt = Legs({2.0, 2.0, 0.5}, 1.0, &rest);
  SegmentationOptions options;
  options.max_distance_m = 2.0;
  const auto bounds = SegmentBounds(gt, options);
  ASSERT_EQ(bounds.size(), 2u);
  EXPECT_NEAR(Distance_m(gt, bounds[0]), 2.0, 1e-9);
  EXPECT_NEAR(Distance_m(gt, bounds[1]), 2.5, 1e-9);
  EXPECT_EQ(bounds[1].second, gt.size() - 1);
}

TEST(SegmentBounds, WithoutRestNearbyEndsAtTheSlowestSample) {
  // One 6 m leg whose speed dips to 0.1 m/s around x = 3.1 m: a 3 m limit
  // ends the segment at the dip (within the 0.75 m look-ahead), not at 3 m.
  std::vector<TrajectorySample> gt = {{0.0, {0.0, 0.0, 0.0}}};
  while (gt.back().T_w_b.x_m < 6.0) {
    const double x_m = gt.back().T_w_b.x_m;
    const double speed = std::abs(x_m - 3.1) < 0.05 ? 0.1 : kSpeed_m_per_s;
    gt.push_back({gt.back().t_s + kDt_s, {x_m + speed * kDt_s, 0.0, 0.0}});
  }
  SegmentationOptions options;
  options.max_distance_m = 3.0;
  const auto bounds = SegmentBounds(gt, options);
  ASSERT_EQ(bounds.size(), 2u);
  EXPECT_NEAR(gt[bounds[0].second].T_w_b.x_m, 3.1, 0.06);
}

TEST(GroundTruthSpeeds, MeasuresTheSpeedOverTheWindow) {
  std::vector<std::pair<double, double>> rest;
  const auto gt = Legs({2.0}, 1.0, &rest);
  const std::vector<double> speeds = GroundTruthSpeeds(gt);
  EXPECT_NEAR(speeds[20], kSpeed_m_per_s, 1e-9);  // Mid-leg.
  EXPECT_NEAR(speeds.back(), 0.0, 1e-12);         // At rest.
}

}  // namespace
}  // namespace odocal::internal
