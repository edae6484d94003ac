#include "odocal/refine/global_start.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ceres/jet.h"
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

bool SameMinimum(const Minimum& a, const Minimum& b) {
  for (int i = 0; i < kNumErrorParams; ++i) {
    if (std::abs(a.params[i] - b.params[i]) > kSameMinimum) return false;
  }
  return true;
}

// Max over every log's path of |d yaw / d E_b| and |d yaw / d E_d| at 'at':
// how fast the predicted headings turn with each parameter.
void HeadingSensitivities(const Terms& terms,
                          const RobotParams& nominal,
                          const double* at,
                          double* per_e_b,
                          double* per_e_d) {
  using Jet = ceres::Jet<double, 2>;
  const auto scales = WheelScalesFromErrors(nominal,
                                            Jet(at[kWheelbaseRatio], 0),
                                            Jet(at[kDiameterRatio], 1),
                                            Jet(at[kScale]));
  *per_e_b = 0.0;
  *per_e_d = 0.0;
  for (const IncrementsPtr& log : terms.logs) {
    Pose2T<Jet> pose;
    for (const CountIncrement& inc : *log) {
      StepExactArc(scales.left_m_per_count * inc.left,
                   scales.right_m_per_count * inc.right,
                   scales.wheelbase_m,
                   &pose);
      *per_e_b = std::max(*per_e_b, std::abs(pose.yaw_rad.v[0]));
      *per_e_d = std::max(*per_e_d, std::abs(pose.yaw_rad.v[1]));
    }
  }
}

int GridPoints(double range, double sensitivity) {
  const double n = std::ceil(range * sensitivity / kGridPhaseStep_rad) + 1.0;
  return int(std::min<double>(kMaxGridPointsPerAxis, std::max(1.0, n)));
}

double GridValue(double lo, double hi, int n, int i) {
  return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * double(i) / double(n - 1);
}

// True when cost[i][j] is finite and no 8-neighbour is lower.
bool IsGridMinimum(
    const std::vector<double>& cost, int n_b, int n_d, int i, int j) {
  const double c = cost[size_t(i) * n_d + j];
  if (!std::isfinite(c)) return false;
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      const int ii = i + di, jj = j + dj;
      if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= n_b || jj >= n_d) {
        continue;
      }
      if (cost[size_t(ii) * n_d + jj] < c) return false;
    }
  }
  return true;
}

}  // namespace

GridScreening ScreenGrid(RefinementState* state) {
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
  std::vector<double> cost(size_t(n_b) * n_d);
  double* params = state->problem->params();
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      params[kWheelbaseRatio] = GridValue(box.e_b_min, box.e_b_max, n_b, i);
      params[kDiameterRatio] = GridValue(box.e_d_min, box.e_d_max, n_d, j);
      params[kScale] = state->given[kScale];
      double& c = cost[size_t(i) * n_d + j];
      if (!state->problem->EvaluateCost(&c)) {
        c = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  grid.num_points = n_b * n_d;
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      if (!IsGridMinimum(cost, n_b, n_d, i, j)) continue;
      grid.minima.push_back({GridValue(box.e_b_min, box.e_b_max, n_b, i),
                             GridValue(box.e_d_min, box.e_d_max, n_d, j),
                             cost[size_t(i) * n_d + j]});
    }
  }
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
    bool near_known = false;
    for (const Minimum& m : *minima) {
      if (std::abs(m.params[kWheelbaseRatio] - g.e_b) <= 1.5 * grid.step_b &&
          std::abs(m.params[kDiameterRatio] - g.e_d) <= 1.5 * grid.step_d) {
        near_known = true;
        break;
      }
    }
    if (near_known) continue;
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
