#include "odocal/refine/global_start.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"

namespace odocal::internal {
namespace {

// Grid step in heading phase. Moving one parameter by one grid step changes
// the predicted heading anywhere along any residual's path by at most this
// much (to first order). The basin of the true minimum measured on 4-16 m
// squares spans about 5 rad of this phase, so a 1 rad step puts several grid
// points inside it.
constexpr double kGridPhaseStep_rad = 1.0;
constexpr int kMaxGridPointsPerAxis = 128;
// Solves from grid minima besides the given start.
constexpr int kMaxGridStarts = 3;
// Two converged solutions closer than this (in E_b, E_d, E_s) are one minimum.
constexpr double kSameMinimum = 1e-6;

// True when grid point (e_b, e_d) lies within 1.5 cells of one of 'minima':
// a solve from it would most likely find that one again, so it is not
// started.
bool NearAnyMinimum(const std::vector<Minimum>& minima,
                    double e_b,
                    double e_d,
                    const GridScreening& grid) {
  return std::any_of(minima.begin(), minima.end(), [&](const Minimum& m) {
    return std::abs(m.params[kWheelbaseRatio] - e_b) <= 1.5 * grid.step_b &&
           std::abs(m.params[kDiameterRatio] - e_d) <= 1.5 * grid.step_d;
  });
}

bool SameMinimum(const Minimum& a, const Minimum& b) {
  for (int i = 0; i < kNumErrorParams; ++i) {
    if (std::abs(a.params[i] - b.params[i]) > kSameMinimum) return false;
  }
  return true;
}

// Max over every log's path of |d yaw / d E_b| and |d yaw / d E_d| at 'at':
// how fast the predicted headings turn with each parameter. The heading after
// a sample is linear in the counts so far, L and R, and needs no arcs:
//   yaw = (k_R R - k_L L) / b,  d yaw / dE_b = -yaw / E_b,
//   d yaw / dE_d = (k_R' R - k_L' L) / b  (k' = d k / dE_d, avg model).
void HeadingSensitivities(const Terms& terms,
                          const RobotParams& nominal,
                          const double* at,
                          double* per_e_b,
                          double* per_e_d) {
  const double e_b = at[kWheelbaseRatio];
  const double e_d = at[kDiameterRatio];
  const WheelScales<double> scales = WheelScalesAt(nominal, at);
  const WheelScaleSlopes by_d = WheelScalesByDiameterRatio(scales, e_d);
  double max_yaw = 0.0;
  *per_e_d = 0.0;
  for (const IncrementsPtr& log : terms.logs) {
    double left = 0.0, right = 0.0;
    for (const CountIncrement& inc : *log) {
      left += inc.left;
      right += inc.right;
      max_yaw = std::max(max_yaw,
                         std::abs(scales.right_m_per_count * right -
                                  scales.left_m_per_count * left));
      *per_e_d = std::max(*per_e_d,
                          std::abs(by_d.right_m_per_count * right -
                                   by_d.left_m_per_count * left));
    }
  }
  *per_e_b = max_yaw / scales.wheelbase_m / e_b;
  *per_e_d /= scales.wheelbase_m;
}

int GridPoints(double range, double sensitivity) {
  const double n = std::ceil(range * sensitivity / kGridPhaseStep_rad) + 1.0;
  return int(std::min<double>(kMaxGridPointsPerAxis, std::max(1.0, n)));
}

double GridValue(double lo, double hi, int n, int i) {
  return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * double(i) / double(n - 1);
}

// The screen's costs: the compressed pass (ScreenCostsWithBound) at every
// point, the exact value pass (ScreenCost) only where a decision needs it.
class GridCosts {
 public:
  // A grid point, [E_b, E_d, E_s] (types.h layout).
  using Params = std::array<double, kNumErrorParams>;
  static_assert(kNumErrorParams == 3);

  GridCosts(RefinementState* state, int n_b, int n_d)
      : state_(state),
        n_b_(n_b),
        n_d_(n_d),
        approx_(size_t(n_b) * n_d),
        bound_(size_t(n_b) * n_d),
        exact_(size_t(n_b) * n_d, kUnknown) {
    std::vector<Params> at;
    at.reserve(size_t(n_b) * n_d);
    for (int i = 0; i < n_b; ++i) {
      for (int j = 0; j < n_d; ++j) at.push_back(Point(i, j));  // Index(i, j).
    }
    std::vector<const double*> points;
    points.reserve(at.size());
    for (const Params& point : at) points.push_back(point.data());
    state->problem->ScreenCostsWithBound(points, &approx_, &bound_);
  }

  Params Point(int i, int j) const {
    const ParameterBox& box = state_->options.box;
    return {GridValue(box.e_b_min, box.e_b_max, n_b_, i),
            GridValue(box.e_d_min, box.e_d_max, n_d_, j),
            state_->given[kScale]};
  }

  // The cost of ScreenCost (NaN where it is not finite).
  double Exact(int i, int j) {
    double& c = exact_[Index(i, j)];
    if (!Known(c)) {
      const Params at = Point(i, j);
      if (!state_->problem->ScreenCost(at.data(), &c)) {
        c = std::numeric_limits<double>::quiet_NaN();
      }
      ++num_exact_;
    }
    return c;
  }

  // Bounds on Exact(i, j) without evaluating it (-inf / +inf: none).
  double Lower(int i, int j) const { return Limit(i, j, -1.0); }
  double Upper(int i, int j) const { return Limit(i, j, 1.0); }

  int num_exact() const { return num_exact_; }

 private:
  // exact_ before it is evaluated (a cost is never negative).
  static constexpr double kUnknown = -std::numeric_limits<double>::infinity();
  static bool Known(double exact) { return exact != kUnknown; }

  size_t Index(int i, int j) const { return size_t(i) * n_d_ + j; }

  double Limit(int i, int j, double side) const {
    const size_t k = Index(i, j);
    if (Known(exact_[k])) return exact_[k];
    if (!std::isfinite(approx_[k])) {
      return side * std::numeric_limits<double>::infinity();
    }
    return approx_[k] + side * bound_[k];
  }

  RefinementState* const state_;
  const int n_b_, n_d_;
  std::vector<double> approx_, bound_, exact_;
  int num_exact_ = 0;
};

// True when Exact(i, j) is finite and no 8-neighbour's Exact is lower, with
// the exact costs evaluated only where the bounds cannot decide.
bool IsGridMinimum(GridCosts* costs, int n_b, int n_d, int i, int j) {
  const auto for_neighbours = [&](auto&& visit) {
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= n_b ||
            jj >= n_d) {
          continue;
        }
        if (!visit(ii, jj)) return false;
      }
    }
    return true;
  };
  // Certainly not a minimum: a neighbour certainly lower.
  const double lower = costs->Lower(i, j);
  if (!for_neighbours(
          [&](int ii, int jj) { return !(costs->Upper(ii, jj) < lower); })) {
    return false;
  }
  const double c = costs->Exact(i, j);
  if (!std::isfinite(c)) return false;
  return for_neighbours([&](int ii, int jj) {
    return costs->Lower(ii, jj) >= c || !(costs->Exact(ii, jj) < c);
  });
}

}  // namespace

GridScreening ScreenGrid(RefinementState* state,
                         const std::vector<Minimum>& known) {
  const ParameterBox& box = state->options.box;
  double per_e_b = 0.0, per_e_d = 0.0;
  HeadingSensitivities(
      state->terms, state->dataset.robot, state->given, &per_e_b, &per_e_d);
  const int n_b = GridPoints(box.e_b_max - box.e_b_min, per_e_b);
  const int n_d = GridPoints(box.e_d_max - box.e_d_min, per_e_d);
  GridScreening grid;
  if (n_b <= 2 && n_d <= 2) return grid;
  grid.step_b = n_b > 1 ? (box.e_b_max - box.e_b_min) / (n_b - 1) : 1.0;
  grid.step_d = n_d > 1 ? (box.e_d_max - box.e_d_min) / (n_d - 1) : 1.0;
  GridCosts costs(state, n_b, n_d);
  grid.num_points = n_b * n_d;
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      const GridCosts::Params at = costs.Point(i, j);
      if (NearAnyMinimum(
              known, at[kWheelbaseRatio], at[kDiameterRatio], grid) ||
          !IsGridMinimum(&costs, n_b, n_d, i, j)) {
        continue;
      }
      grid.minima.push_back(
          {at[kWheelbaseRatio], at[kDiameterRatio], costs.Exact(i, j)});
    }
  }
  grid.num_exact_points = costs.num_exact();
  std::sort(grid.minima.begin(),
            grid.minima.end(),
            [](const GridMinimum& a, const GridMinimum& b) {
              return a.cost < b.cost;
            });
  return grid;
}

void SolveFromGridMinima(RefinementState* state,
                         const GridScreening& grid,
                         std::vector<Minimum>* minima,
                         int* num_starts) {
  int solved = 0;
  for (const GridMinimum& g : grid.minima) {
    if (solved >= kMaxGridStarts) break;
    if (NearAnyMinimum(*minima, g.e_b, g.e_d, grid)) continue;
    const double start[kNumErrorParams] = {g.e_b, g.e_d, state->given[kScale]};
    const Minimum found = SolveFrom(
        start, state->solver, state->options.verbosity, state->problem.get());
    ++solved;
    ++*num_starts;
    bool known = false;
    for (const Minimum& m : *minima) known |= SameMinimum(m, found);
    if (!known) minima->push_back(found);
  }
}

std::vector<Minimum> DistinctMinima(std::vector<Minimum> minima) {
  std::sort(minima.begin(),
            minima.end(),
            [](const Minimum& a, const Minimum& b) { return a.cost < b.cost; });
  std::vector<Minimum> distinct;
  for (const Minimum& m : minima) {
    bool known = false;
    for (const Minimum& d : distinct) known |= SameMinimum(d, m);
    if (!known) distinct.push_back(m);
  }
  return distinct;
}

}  // namespace odocal::internal
