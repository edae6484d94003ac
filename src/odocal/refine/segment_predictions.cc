#include "odocal/refine/segment_predictions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "glog/logging.h"

namespace odocal::internal {
namespace {

// d sinc(u) / du given the step's sin, cos and sinc of u: (cos u - sinc u) / u,
// or the derivative of SincFromSin's Taylor series where SincFromSin uses it
// (the same branch, so that the Jet twin's derivative is matched).
double SincDerivative(double u, double cos_u, double sinc_u) {
  if (std::abs(u) < kSincTaylorThreshold) {
    const double u2 = u * u;
    return -u / 3.0 + u * u2 / 30.0;
  }
  return (cos_u - sinc_u) / u;
}

// d(x, y, theta) / dE for one parameter E, carried along the steps.
struct PoseDerivative {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Advances 'd' by one step whose chord and half-turn move with E by d_chord,
// d_half.
void StepDerivative(const ArcStep<double>& step,
                    double d_chord,
                    double d_half,
                    PoseDerivative* d) {
  const double chord_d_mid = step.chord_m * (d->yaw + d_half);
  d->x += d_chord * step.cos_mid - chord_d_mid * step.sin_mid;
  d->y += d_chord * step.sin_mid + chord_d_mid * step.cos_mid;
  d->yaw += 2.0 * d_half;
}

// A distinct increment's step quantities and how its chord and half-turn
// move with E_b and E_d (d ds / dE_b = 0).
struct JacobianIncrement {
  ArcIncrement<double> arc;
  double d_chord_b, d_half_b;
  double d_chord_d, d_half_d;
};

uint64_t Bits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

// A 64-bit mix (the MurmurHash3 finaliser) of an increment's bit patterns.
uint64_t HashIncrement(uint64_t left_bits, uint64_t right_bits) {
  uint64_t h = left_bits ^ (right_bits * 0x9e3779b97f4a7c15ULL);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  return h;
}

// The screen merges at most this many samples into one arc.
constexpr size_t kMaxScreenArcSamples = 64;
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

// The bound factor of merging samples [0, n) of 'inc' (one travel sign)
// into one arc. With L_j, R_j the counts after sample j, L, R the totals,
// s the arc length and the heading theta linear in the counts, the heading
// at vertex j departs from the merged arc's (linear in s) by
//   delta_j = k_L k_R X_j / (b S),  X_j = R_j L - L_j R,  S = (k_R R + k_L L)/2
// and |p - p_merged| <= int |theta - theta_merged| ds
//                    <= sum_j max(|delta_{j-1}|, |delta_j|) |ds_j|.
// |ds_j| / |S| <= max(E_d, 1/E_d) w_j, w_j = (|l_j| + |r_j|) / (|L| + |R|)
// (k_R / k_L = E_d), so the factor is sum_j max(|X_{j-1}|, |X_j|) w_j.
double ArcBoundFactor(const CountIncrement* inc, size_t n) {
  double total_left = 0.0, total_right = 0.0, total_abs = 0.0;
  for (size_t j = 0; j < n; ++j) {
    total_left += inc[j].left;
    total_right += inc[j].right;
    total_abs += std::abs(inc[j].left) + std::abs(inc[j].right);
  }
  double left = 0.0, right = 0.0, x_before = 0.0, factor = 0.0;
  for (size_t j = 0; j < n; ++j) {
    left += inc[j].left;
    right += inc[j].right;
    const double x = std::abs(right * total_left - left * total_right);
    factor += std::max(x_before, x) *
              (std::abs(inc[j].left) + std::abs(inc[j].right)) / total_abs;
    x_before = x;
  }
  return factor;
}

std::vector<IndexedLog> IndexAll(const std::vector<IncrementsPtr>& logs) {
  std::vector<IndexedLog> indexed;
  for (const IncrementsPtr& log : logs) {
    CHECK(log != nullptr);
    indexed.push_back(IndexLog(*log));
  }
  return indexed;
}

}  // namespace

ScreenLog CompressForScreen(const std::vector<CountIncrement>& increments,
                            double max_arc_bound_counts2) {
  ScreenLog log;
  const size_t n = increments.size();
  for (size_t i = 0; i < n;) {
    const int sign = TravelSign(increments[i]);
    size_t run = 1;
    while (sign != 0 && run < kMaxScreenArcSamples && i + run < n &&
           TravelSign(increments[i + run]) == sign) {
      ++run;
    }
    double factor = run > 1 ? ArcBoundFactor(&increments[i], run) : 0.0;
    while (run > 1 && factor > max_arc_bound_counts2) {
      run /= 2;
      factor = run > 1 ? ArcBoundFactor(&increments[i], run) : 0.0;
    }
    CountIncrement arc;
    for (size_t j = i; j < i + run; ++j) {
      arc.left += increments[j].left;
      arc.right += increments[j].right;
    }
    log.arcs.push_back(arc);
    log.bound_counts2 += factor;
    i += run;
  }
  return log;
}

double ScreenBoundScale(const RobotParams& nominal, const double* errors) {
  const double e_d = errors[kDiameterRatio];
  const WheelScales<double> scales = WheelScalesFromErrors(
      nominal, errors[kWheelbaseRatio], e_d, errors[kScale]);
  return scales.left_m_per_count * scales.right_m_per_count /
         scales.wheelbase_m * std::max(e_d, 1.0 / e_d);
}

IndexedLog IndexLog(const std::vector<CountIncrement>& increments) {
  IndexedLog log;
  log.of_sample.resize(increments.size());
  // Open addressing on the bit patterns, at most half full: equal bits are
  // equal steps (the same template arithmetic on the same inputs).
  constexpr uint32_t kEmpty = ~uint32_t(0);
  size_t capacity = 16;
  while (capacity < 2 * increments.size()) capacity *= 2;
  std::vector<uint32_t> slots(capacity, kEmpty);
  for (size_t i = 0; i < increments.size(); ++i) {
    const uint64_t left = Bits(increments[i].left);
    const uint64_t right = Bits(increments[i].right);
    size_t slot = HashIncrement(left, right) & (capacity - 1);
    while (slots[slot] != kEmpty &&
           !(Bits(log.distinct[slots[slot]].left) == left &&
             Bits(log.distinct[slots[slot]].right) == right)) {
      slot = (slot + 1) & (capacity - 1);
    }
    if (slots[slot] == kEmpty) {
      slots[slot] = uint32_t(log.distinct.size());
      log.distinct.push_back(increments[i]);
    }
    log.of_sample[i] = slots[slot];
  }
  return log;
}

Pose2T<SegmentPrediction::Jet> IntegrateWithJacobian(const IndexedLog& log,
                                                     const RobotParams& nominal,
                                                     const double* errors) {
  const double e_b = errors[kWheelbaseRatio];
  const double e_d = errors[kDiameterRatio];
  const double e_s = errors[kScale];
  const WheelScales<double> scales =
      WheelScalesFromErrors(nominal, e_b, e_d, e_s);
  // d k / dE_d of each wheel scale (the avg diameter model).
  const double d_left_d = -scales.left_m_per_count / (e_d + 1.0);
  const double d_right_d = scales.right_m_per_count / (e_d * (e_d + 1.0));
  const double half_d_per_count = 0.5 / scales.wheelbase_m;
  std::vector<JacobianIncrement> table(log.distinct.size());
  for (size_t k = 0; k < table.size(); ++k) {
    const CountIncrement& inc = log.distinct[k];
    JacobianIncrement& entry = table[k];
    entry.arc = MakeArcIncrement(scales.left_m_per_count * inc.left,
                                 scales.right_m_per_count * inc.right,
                                 scales.wheelbase_m);
    const ArcIncrement<double>& arc = entry.arc;
    const double d_sinc =
        SincDerivative(arc.half_rad, arc.cos_half, arc.sinc_half);
    // d chord = d ds sinc(h) + ds sinc'(h) d h.
    entry.d_half_b = -arc.half_rad / e_b;
    entry.d_chord_b = arc.ds_m * d_sinc * entry.d_half_b;
    const double right_d = d_right_d * inc.right;
    const double left_d = d_left_d * inc.left;
    const double d_ds_d = 0.5 * (right_d + left_d);
    entry.d_half_d = half_d_per_count * (right_d - left_d);
    entry.d_chord_d =
        d_ds_d * arc.sinc_half + arc.ds_m * d_sinc * entry.d_half_d;
  }
  ArcState<double> state = MakeArcState(Pose2T<double>());
  PoseDerivative by_b, by_d;
  for (const uint32_t k : log.of_sample) {
    const JacobianIncrement& inc = table[k];
    const ArcStep<double> step = MakeArcStep(inc.arc, state);
    StepDerivative(step, inc.d_chord_b, inc.d_half_b, &by_b);
    StepDerivative(step, inc.d_chord_d, inc.d_half_d, &by_d);
    AdvanceArcState(step, &state);
  }
  using Jet = SegmentPrediction::Jet;
  const Pose2T<double>& pose = state.pose;
  const auto with_derivatives =
      [&](double value, double by_e_b, double by_e_d, double homogeneity) {
        Jet jet(value);
        jet.v[kWheelbaseRatio] = by_e_b;
        jet.v[kDiameterRatio] = by_e_d;
        // Euler: E_s d/dE_s + E_b d/dE_b = homogeneity x value.
        jet.v[kScale] = (homogeneity * value - e_b * by_e_b) / e_s;
        return jet;
      };
  return {with_derivatives(pose.x_m, by_b.x, by_d.x, 1.0),
          with_derivatives(pose.y_m, by_b.y, by_d.y, 1.0),
          with_derivatives(pose.yaw_rad, by_b.yaw, by_d.yaw, 0.0)};
}

Pose2T<SegmentPrediction::Jet> IntegrateWithJacobian(
    const std::vector<CountIncrement>& increments,
    const RobotParams& nominal,
    const double* errors) {
  return IntegrateWithJacobian(IndexLog(increments), nominal, errors);
}

SegmentPredictions::SegmentPredictions(std::vector<IncrementsPtr> logs,
                                       const RobotParams& nominal,
                                       const double* errors)
    : logs_(std::move(logs)),
      nominal_(nominal),
      indexed_(IndexAll(logs_)),
      errors_(errors),
      predictions_(logs_.size()) {
  CHECK(errors_ != nullptr);
}

void SegmentPredictions::PrepareForEvaluation(bool /*evaluate_jacobians*/,
                                              bool new_evaluation_point) {
  // Problem::Evaluate calls always say "new point"; the refinement evaluates
  // the Jacobian and the raw residuals at one point in turn.
  if (has_value_ &&
      (!new_evaluation_point ||
       std::equal(errors_, errors_ + kNumErrorParams, last_errors_))) {
    return;
  }
  std::copy(errors_, errors_ + kNumErrorParams, last_errors_);
  for (size_t i = 0; i < logs_.size(); ++i) {
    predictions_[i].T_b0_b1 =
        IntegrateWithJacobian(indexed_[i], nominal_, errors_);
  }
  has_value_ = true;
  ++num_passes_;
}

void SegmentPredictions::IntegrateValues(
    const double* errors, std::vector<Pose2T<double>>* poses) const {
  const WheelScales<double> scales =
      WheelScalesFromErrors(nominal_,
                            errors[kWheelbaseRatio],
                            errors[kDiameterRatio],
                            errors[kScale]);
  poses->resize(logs_.size());
  std::vector<ArcIncrement<double>> table;
  for (size_t i = 0; i < logs_.size(); ++i) {
    const IndexedLog& log = indexed_[i];
    table.resize(log.distinct.size());
    for (size_t k = 0; k < table.size(); ++k) {
      table[k] =
          MakeArcIncrement(scales.left_m_per_count * log.distinct[k].left,
                           scales.right_m_per_count * log.distinct[k].right,
                           scales.wheelbase_m);
    }
    // IntegrateIncrements' steps, the increments' parts looked up.
    ArcState<double> state = MakeArcState(Pose2T<double>());
    for (const uint32_t k : log.of_sample) {
      AdvanceArcState(MakeArcStep(table[k], state), &state);
    }
    (*poses)[i] = state.pose;
  }
}

void SegmentPredictions::IntegrateScreenLogs(const double* errors,
                                             std::vector<Pose2T<double>>* poses,
                                             std::vector<double>* bounds_m) {
  if (screen_logs_.empty()) {
    const double unit[kNumErrorParams] = {1.0, 1.0, 1.0};
    const double max_factor =
        kMaxScreenArcError_m / ScreenBoundScale(nominal_, unit);
    for (const IncrementsPtr& log : logs_) {
      screen_logs_.push_back(CompressForScreen(*log, max_factor));
    }
  }
  const WheelScales<double> scales =
      WheelScalesFromErrors(nominal_,
                            errors[kWheelbaseRatio],
                            errors[kDiameterRatio],
                            errors[kScale]);
  const double scale = ScreenBoundScale(nominal_, errors);
  poses->resize(logs_.size());
  bounds_m->resize(logs_.size());
  for (size_t i = 0; i < logs_.size(); ++i) {
    (*poses)[i] = IntegrateIncrements(screen_logs_[i].arcs, scales);
    (*bounds_m)[i] = scale * screen_logs_[i].bound_counts2;
  }
}

const SegmentPrediction* SegmentPredictions::prediction(int log) const {
  CHECK_GE(log, 0);
  CHECK_LT(size_t(log), predictions_.size());
  return &predictions_[size_t(log)];
}

}  // namespace odocal::internal
