#include "odocal/refine/global_start.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/simulation.h"
#include "test_util/jitter.h"

namespace odocal::internal {
namespace {

Minimum At(double e_b, double e_d, double cost) {
  Minimum m;
  m.params[kWheelbaseRatio] = e_b;
  m.params[kDiameterRatio] = e_d;
  m.cost = cost;
  return m;
}

TEST(DistinctMinima, SortsByCostAndMergesSolutionsWithin1e6) {
  const std::vector<Minimum> distinct = DistinctMinima(
      {At(1.0, 1.0, 5.0), At(1.1, 1.0, 2.0), At(1.0 + 1e-7, 1.0, 4.0)});
  ASSERT_EQ(distinct.size(), 2u);
  EXPECT_EQ(distinct[0].cost, 2.0);
  EXPECT_EQ(distinct[1].cost, 4.0);  // The lower of the two merged.
}

// A 4 m square, 3 + 3 runs, every reading after the first jittered by an
// independent -1, 0 or +1 count per wheel (as real encoders).
Dataset JitteredSquare(double endpoint_std_m, uint64_t seed) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {0.99, 1.01, 1.0};
  options.runs_per_direction = 3;
  options.endpoint_std_m = endpoint_std_m;
  options.seed = seed;
  Dataset dataset;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, nullptr));
  testing::JitterReadings(seed, &dataset);
  return dataset;
}

// The minima of the exact pass at every grid point (the screen before the
// compressed pass), by the 8-neighbour rule.
std::vector<GridMinimum> BruteForceMinima(RefinementState* state,
                                          const GridScreening& grid) {
  const ParameterBox& box = state->options.box;
  const int n_b =
      int(std::lround((box.e_b_max - box.e_b_min) / grid.step_b)) + 1;
  const int n_d =
      int(std::lround((box.e_d_max - box.e_d_min) / grid.step_d)) + 1;
  EXPECT_EQ(n_b * n_d, grid.num_points);
  const auto value = [&](double lo, double hi, int n, int i) {
    return lo + (hi - lo) * double(i) / double(n - 1);
  };
  std::vector<double> cost(size_t(n_b) * n_d);
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      const double at[3] = {value(box.e_b_min, box.e_b_max, n_b, i),
                            value(box.e_d_min, box.e_d_max, n_d, j),
                            state->given[kScale]};
      double& c = cost[size_t(i) * n_d + j];
      if (!state->problem->ScreenCost(at, &c)) c = NAN;
    }
  }
  std::vector<GridMinimum> minima;
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      const double c = cost[size_t(i) * n_d + j];
      bool lowest = std::isfinite(c);
      for (int ii = std::max(0, i - 1); ii <= std::min(n_b - 1, i + 1); ++ii) {
        for (int jj = std::max(0, j - 1); jj <= std::min(n_d - 1, j + 1);
             ++jj) {
          if (cost[size_t(ii) * n_d + jj] < c) lowest = false;
        }
      }
      if (lowest) {
        minima.push_back({value(box.e_b_min, box.e_b_max, n_b, i),
                          value(box.e_d_min, box.e_d_max, n_d, j),
                          c});
      }
    }
  }
  std::sort(minima.begin(), minima.end(), [](const auto& a, const auto& b) {
    return a.cost < b.cost;
  });
  return minima;
}

TEST(ScreenGrid, FindsTheMinimaOfTheExactPassAtEveryPoint) {
  // Table-1 noise (29.3 cm, known) and 2 cm (tighter: larger whitened
  // bounds), and a Huber loss (automatic scale).
  for (const double std_m : {0.293, 0.02}) {
    for (const LossType loss : {LossType::kNone, LossType::kHuber}) {
      const Dataset dataset = JitteredSquare(std_m, 5);
      RefinementOptions options;
      options.loss = loss;
      Terms terms;
      ASSERT_TRUE(
          BuildTerms(dataset, options.segmentation, {}, &terms, nullptr));
      RefinementState state(
          dataset, options, terms, SolveMode(), ErrorParams());
      std::string reason;
      ASSERT_TRUE(state.Rebuild(&reason)) << reason;
      const GridScreening grid = ScreenGrid(&state, {});
      ASSERT_GT(grid.num_points, 0);
      const std::vector<GridMinimum> expected = BruteForceMinima(&state, grid);
      ASSERT_EQ(grid.minima.size(), expected.size()) << std_m;
      for (size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(grid.minima[k].e_b, expected[k].e_b) << k;
        EXPECT_EQ(grid.minima[k].e_d, expected[k].e_d) << k;
        EXPECT_EQ(grid.minima[k].cost, expected[k].cost) << k;
      }
      // The point of the compressed pass: few exact evaluations.
      EXPECT_LT(grid.num_exact_points, grid.num_points / 2) << std_m;
    }
  }
}

TEST(ScreenGrid, LeavesOutThePointsNearAKnownMinimum) {
  // The jittered square with 2 cm noise (the tighter whitened bounds), the
  // known minimum at a grid minimum of the exact pass: the screen returns
  // the other minima of the exact pass, those more than 1.5 cells away in
  // either parameter, and spends no more exact costs than without it.
  const Dataset dataset = JitteredSquare(0.02, 5);
  RefinementOptions options;
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, options.segmentation, {}, &terms, nullptr));
  RefinementState state(dataset, options, terms, SolveMode(), ErrorParams());
  std::string reason;
  ASSERT_TRUE(state.Rebuild(&reason)) << reason;
  const GridScreening all = ScreenGrid(&state, {});
  const std::vector<GridMinimum> exact = BruteForceMinima(&state, all);
  ASSERT_FALSE(exact.empty());
  for (const GridMinimum& k : exact) {
    const std::vector<Minimum> known = {At(k.e_b, k.e_d, k.cost)};
    const GridScreening grid = ScreenGrid(&state, known);
    std::vector<GridMinimum> expected;
    for (const GridMinimum& g : exact) {
      if (std::abs(g.e_b - k.e_b) > 1.5 * all.step_b ||
          std::abs(g.e_d - k.e_d) > 1.5 * all.step_d) {
        expected.push_back(g);
      }
    }
    ASSERT_EQ(grid.minima.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(grid.minima[i].e_b, expected[i].e_b) << i;
      EXPECT_EQ(grid.minima[i].e_d, expected[i].e_d) << i;
      EXPECT_EQ(grid.minima[i].cost, expected[i].cost) << i;
    }
    EXPECT_LE(grid.num_exact_points, all.num_exact_points);
  }
}

}  // namespace
}  // namespace odocal::internal
