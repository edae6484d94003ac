#include "odocal/refine/passes/screen.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace odocal::internal {
namespace {

// The screen merges at most this many samples into one arc (fewer where the
// bound would pass kMaxScreenArcError_m). 256, not 64: the ten jittered runs
// of BM_RefineJittered merge into 82 arcs instead of 162 at the same bound,
// and no grid point more needs its exact cost there or on the 16 m square.
constexpr size_t kMaxScreenArcSamples = 256;
// The bound on one merged arc's position error at the nominal robot (the
// bound scales with the parameters through ScreenBoundScale; ~1.3x over the
// default box).
constexpr double kMaxScreenArcError_m = 1e-3;

// +1: both wheels forward (or one still) and moving; -1: both backward;
// 0: the wheels turn against each other, or no motion.
int TravelSign(const CountIncrement& inc) {
  if (inc.left >= 0.0 && inc.right >= 0.0 && inc.left + inc.right > 0.0) {
    return 1;
  }
  if (inc.left <= 0.0 && inc.right <= 0.0 && inc.left + inc.right < 0.0) {
    return -1;
  }
  return 0;
}

// +1: the right wheel forward and the left backward, so the heading rises
// at any wheel scales; -1: the reverse; 0: otherwise.
int TurnSign(const CountIncrement& inc) {
  if (inc.right > 0.0 && inc.left < 0.0) return 1;
  if (inc.right < 0.0 && inc.left > 0.0) return -1;
  return 0;
}

// The sums over the samples of a run, added in sample order: the merged
// arc (left, right) and the sum of |l| + |r| (abs).
struct RunTotals {
  double left = 0.0, right = 0.0, abs = 0.0;

  void Add(const CountIncrement& inc) {
    left += inc.left;
    right += inc.right;
    abs += std::abs(inc.left) + std::abs(inc.right);
  }
};

RunTotals TotalsOf(const CountIncrement* inc, size_t n) {
  RunTotals totals;
  for (size_t j = 0; j < n; ++j) totals.Add(inc[j]);
  return totals;
}

// The bound factor of merging samples [0, n) of 'inc' (one travel sign)
// into one arc. With L_j, R_j the counts after sample j, L, R the totals,
// s the arc length and the heading theta linear in the counts, the heading
// at vertex j departs from the merged arc's (linear in s) by
//   delta_j = k_L k_R X_j / (b S),  X_j = R_j L - L_j R,  S = (k_R R + k_L L)/2
// and |p - p_merged| <= int |theta - theta_merged| ds
//                    <= sum_j max(|delta_{j-1}|, |delta_j|) |ds_j|.
// |ds_j| / |S| <= max(E_d, 1/E_d) w_j, w_j = (|l_j| + |r_j|) / (|L| + |R|)
// (k_R / k_L = E_d), so the factor is sum_j max(|X_{j-1}|, |X_j|) w_j.
// 'totals' are those of the n samples (RunTotals).
double ArcBoundFactor(const CountIncrement* inc,
                      size_t n,
                      const RunTotals& totals) {
  double left = 0.0, right = 0.0, x_before = 0.0, weighted = 0.0;
  for (size_t j = 0; j < n; ++j) {
    left += inc[j].left;
    right += inc[j].right;
    const double x = std::abs(right * totals.left - left * totals.right);
    weighted += std::max(x_before, x) *
                (std::abs(inc[j].left) + std::abs(inc[j].right));
    x_before = x;
  }
  return weighted / totals.abs;
}

// The bound factor of merging samples [0, n) of 'inc' (one turn sign) into
// one arc, in the units of ArcBoundFactor, from the samples' totals.
// Within a sample the exact arc turns at a constant ds / dtheta; with the
// heading as the parameter (monotone: every sample turns the same way) the
// run's displacement is int rho(theta) e^(i theta) dtheta, and its merged
// arc's the same with rho = S / Theta over the same headings. Sample j adds
// c_j a_j to their difference, with a_j the mean of e^(i theta) over the
// sample and
//   c_j = ds_j - (S / Theta) dtheta_j = k_L k_R X_j / (k_R R - k_L L),
//   X_j = l_j R - r_j L.
// The c_j sum to zero, so the difference is sum_j c_j (a_j - e^(i theta*))
// for the mid heading theta* (at counts L/2, R/2), and |a_j - e^(i theta*)|
// is at most the heading's distance from theta* at either end of sample j,
// <= max(k_L, k_R) M_j / b with M_j that end's |L_j - L/2| + |R_j - R/2|.
// With |k_R R - k_L L| >= min(k_L, k_R) (|L| + |R|) (L, R of opposite
// signs) and k_R / k_L = E_d, the error is at most
//   k_L k_R / b max(E_d, 1/E_d) sum_j |X_j| M_j / (|L| + |R|).
double TurnBoundFactor(const CountIncrement* inc,
                       size_t n,
                       const RunTotals& totals) {
  const double total_left = totals.left, total_right = totals.right;
  const double mid_left = 0.5 * total_left, mid_right = 0.5 * total_right;
  double left = 0.0, right = 0.0, sum = 0.0;
  double m_before = std::abs(mid_left) + std::abs(mid_right);
  for (size_t j = 0; j < n; ++j) {
    left += inc[j].left;
    right += inc[j].right;
    const double m = std::abs(left - mid_left) + std::abs(right - mid_right);
    sum += std::abs(inc[j].left * total_right - inc[j].right * total_left) *
           std::max(m_before, m);
    m_before = m;
  }
  return sum / (std::abs(total_left) + std::abs(total_right));
}
}  // namespace

ScreenLog CompressForScreen(const std::vector<CountIncrement>& increments,
                            double max_arc_bound_counts2) {
  ScreenLog log;
  const size_t n = increments.size();
  for (size_t i = 0; i < n;) {
    // Runs of one travel sign, else of one turn sign, else one sample.
    const int travel = TravelSign(increments[i]);
    const int turn = travel != 0 ? 0 : TurnSign(increments[i]);
    const auto same_kind = [&](const CountIncrement& inc) {
      return travel != 0 ? TravelSign(inc) == travel : TurnSign(inc) == turn;
    };
    // The run and its totals in one pass (the halves' totals, when the
    // bound asks for them, in another).
    const CountIncrement* const first = &increments[i];
    size_t run = 1;
    RunTotals totals;
    totals.Add(first[0]);
    if (travel != 0 || turn != 0) {
      while (run < kMaxScreenArcSamples && i + run < n &&
             same_kind(first[run])) {
        totals.Add(first[run++]);
      }
    }
    const auto factor_of = [&](size_t length) {
      if (length == 1) return 0.0;
      return travel != 0 ? ArcBoundFactor(first, length, totals)
                         : TurnBoundFactor(first, length, totals);
    };
    double factor = factor_of(run);
    while (run > 1 && factor > max_arc_bound_counts2) {
      run /= 2;
      totals = TotalsOf(first, run);
      factor = factor_of(run);
    }
    log.arcs.push_back(run == 1 ? *first
                                : CountIncrement{totals.left, totals.right});
    log.bound_counts2 += factor;
    i += run;
  }
  return log;
}

double ScreenBoundScale(const RobotParams& nominal, const double* errors) {
  const double e_d = errors[kDiameterRatio];
  const WheelScales<double> scales = WheelScalesAt(nominal, errors);
  return scales.left_m_per_count * scales.right_m_per_count /
         scales.wheelbase_m * std::max(e_d, 1.0 / e_d);
}

double PolynomialTrigBound(const WheelScales<double>& scales,
                           double abs_left_counts,
                           double abs_right_counts) {
  return (2.0 * kArcStateResyncSteps + 4.0) * kPolynomialSinCosError * 0.5 *
         (scales.left_m_per_count * abs_left_counts +
          scales.right_m_per_count * abs_right_counts);
}

ScreenLogs::ScreenLogs(std::vector<IncrementsPtr> logs,
                       const RobotParams& nominal)
    : logs_(std::move(logs)), nominal_(nominal) {}

void ScreenLogs::Integrate(const std::vector<const double*>& points,
                           std::vector<Pose2T<double>>* poses,
                           std::vector<double>* bounds_m) {
  if (indexed_.begin.empty()) {
    const double unit[kNumErrorParams] = {1.0, 1.0, 1.0};
    const double max_factor =
        kMaxScreenArcError_m / ScreenBoundScale(nominal_, unit);
    std::vector<IncrementsPtr> arcs;
    for (const IncrementsPtr& log : logs_) {
      ScreenLog screen = CompressForScreen(*log, max_factor);
      Bound bound{screen.bound_counts2, 0.0, 0.0};
      for (const CountIncrement& arc : screen.arcs) {
        bound.abs_left_counts += std::abs(arc.left);
        bound.abs_right_counts += std::abs(arc.right);
      }
      bounds_.push_back(bound);
      arcs.push_back(std::make_shared<const std::vector<CountIncrement>>(
          std::move(screen.arcs)));
    }
    // The turns' samples repeat (kept one by one, and alike across runs).
    indexed_ = IndexLogs(arcs);
  }
  IntegrateValuesAt(indexed_,
                    nominal_,
                    points,
                    poses,
                    LaneWidth::kWidest,
                    Trigonometry::kPolynomial);
  bounds_m->resize(points.size() * logs_.size());
  for (size_t p = 0; p < points.size(); ++p) {
    const double* errors = points[p];
    const double scale = ScreenBoundScale(nominal_, errors);
    const WheelScales<double> scales = WheelScalesAt(nominal_, errors);
    for (size_t i = 0; i < logs_.size(); ++i) {
      const Bound& bound = bounds_[i];
      (*bounds_m)[p * logs_.size() + i] =
          scale * bound.counts2 + PolynomialTrigBound(scales,
                                                      bound.abs_left_counts,
                                                      bound.abs_right_counts);
    }
  }
}

}  // namespace odocal::internal
