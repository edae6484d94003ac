#include "odocal/refine/segment_predictions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "glog/logging.h"
#include "odocal/core/lanes.h"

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
template <typename T>
struct PoseDerivative {
  T x = T(0.0);
  T y = T(0.0);
  T yaw = T(0.0);
};

// Advances 'd' by one step 'inc' from mid heading 'mid', whose chord and
// half-turn move with E by d_chord, d_half.
template <typename T>
void StepDerivative(const ArcIncrement<T>& inc,
                    const MidHeading<T>& mid,
                    const T& d_chord,
                    const T& d_half,
                    PoseDerivative<T>* d) {
  const T chord_d_mid = inc.chord_m * (d->yaw + d_half);
  d->x += d_chord * mid.cos_mid - chord_d_mid * mid.sin_mid;
  d->y += d_chord * mid.sin_mid + chord_d_mid * mid.cos_mid;
  d->yaw += T(2.0) * d_half;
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

// The table of the distinct increments at 'errors'.
void MakeJacobianTable(const std::vector<CountIncrement>& distinct,
                       const RobotParams& nominal,
                       const double* errors,
                       std::vector<JacobianIncrement>* table) {
  const double e_b = errors[kWheelbaseRatio];
  const double e_d = errors[kDiameterRatio];
  const WheelScales<double> scales =
      WheelScalesFromErrors(nominal, e_b, e_d, errors[kScale]);
  const WheelScaleSlopes by_d = WheelScalesByDiameterRatio(scales, e_d);
  const double half_d_per_count = 0.5 / scales.wheelbase_m;
  table->resize(distinct.size());
  for (size_t k = 0; k < table->size(); ++k) {
    const CountIncrement& inc = distinct[k];
    JacobianIncrement& entry = (*table)[k];
    entry.arc = MakeArcIncrement(scales.left_m_per_count * inc.left,
                                 scales.right_m_per_count * inc.right,
                                 scales.wheelbase_m);
    const ArcIncrement<double>& arc = entry.arc;
    const double d_sinc =
        SincDerivative(arc.half_rad, arc.cos_half, arc.sinc_half);
    // d chord = d ds sinc(h) + ds sinc'(h) d h.
    entry.d_half_b = -arc.half_rad / e_b;
    entry.d_chord_b = arc.ds_m * d_sinc * entry.d_half_b;
    const double right_d = by_d.right_m_per_count * inc.right;
    const double left_d = by_d.left_m_per_count * inc.left;
    const double d_ds_d = 0.5 * (right_d + left_d);
    entry.d_half_d = half_d_per_count * (right_d - left_d);
    entry.d_chord_d =
        d_ds_d * arc.sinc_half + arc.ds_m * d_sinc * entry.d_half_d;
  }
}

// One log's integration so far (two logs' with T = Lanes2): the
// template's state and d/dE_b, d/dE_d.
template <typename T>
struct JacobianLane {
  ArcState<T> state = MakeArcState(Pose2T<T>());
  PoseDerivative<T> by_b, by_d;
};

template <typename T>
void StepLane(const ArcIncrement<T>& arc,
              const T& d_chord_b,
              const T& d_half_b,
              const T& d_chord_d,
              const T& d_half_d,
              JacobianLane<T>* lane) {
  const MidHeading<T> mid = MidHeadingOf(arc, lane->state);
  StepDerivative(arc, mid, d_chord_b, d_half_b, &lane->by_b);
  StepDerivative(arc, mid, d_chord_d, d_half_d, &lane->by_d);
  AdvanceArcState(arc, mid, &lane->state);
}

void StepLane(const JacobianIncrement& inc, JacobianLane<double>* lane) {
  StepLane(
      inc.arc, inc.d_chord_b, inc.d_half_b, inc.d_chord_d, inc.d_half_d, lane);
}

// Steps two logs at once, 'a' in lane 0 and 'b' in lane 1.
void StepLanes(const JacobianIncrement& a,
               const JacobianIncrement& b,
               JacobianLane<Lanes2>* lanes) {
  ArcIncrement<Lanes2> arc;
  arc.chord_m = Lanes2(a.arc.chord_m, b.arc.chord_m);
  arc.dtheta_rad = Lanes2(a.arc.dtheta_rad, b.arc.dtheta_rad);
  arc.cos_half = Lanes2(a.arc.cos_half, b.arc.cos_half);
  arc.sin_half = Lanes2(a.arc.sin_half, b.arc.sin_half);
  StepLane(arc,
           Lanes2(a.d_chord_b, b.d_chord_b),
           Lanes2(a.d_half_b, b.d_half_b),
           Lanes2(a.d_chord_d, b.d_chord_d),
           Lanes2(a.d_half_d, b.d_half_d),
           lanes);
}

// Lane 'i' of 'lanes' as a lane of its own.
JacobianLane<double> SplitLane(const JacobianLane<Lanes2>& lanes, int i) {
  JacobianLane<double> lane;
  lane.state.pose = {lanes.state.pose.x_m[i],
                     lanes.state.pose.y_m[i],
                     lanes.state.pose.yaw_rad[i]};
  lane.state.cos_yaw = lanes.state.cos_yaw[i];
  lane.state.sin_yaw = lanes.state.sin_yaw[i];
  lane.state.steps_since_resync = lanes.state.steps_since_resync;
  const auto of = [i](const PoseDerivative<Lanes2>& d) {
    return PoseDerivative<double>{d.x[i], d.y[i], d.yaw[i]};
  };
  lane.by_b = of(lanes.by_b);
  lane.by_d = of(lanes.by_d);
  return lane;
}

// The lane's pose with d/d[E_b, E_d, E_s].
Pose2T<SegmentPrediction::Jet> LanePose(const JacobianLane<double>& lane,
                                        const double* errors) {
  const double e_b = errors[kWheelbaseRatio];
  const double e_s = errors[kScale];
  using Jet = SegmentPrediction::Jet;
  const auto with_derivatives =
      [&](double value, double by_e_b, double by_e_d, double homogeneity) {
        Jet jet(value);
        jet.v[kWheelbaseRatio] = by_e_b;
        jet.v[kDiameterRatio] = by_e_d;
        // Euler: E_s d/dE_s + E_b d/dE_b = homogeneity x value.
        jet.v[kScale] = (homogeneity * value - e_b * by_e_b) / e_s;
        return jet;
      };
  const Pose2T<double>& pose = lane.state.pose;
  const PoseDerivative<double>& b = lane.by_b;
  const PoseDerivative<double>& d = lane.by_d;
  return {with_derivatives(pose.x_m, b.x, d.x, 1.0),
          with_derivatives(pose.y_m, b.y, d.y, 1.0),
          with_derivatives(pose.yaw_rad, b.yaw, d.yaw, 0.0)};
}

// The template's steps of every log of 'logs' at 2 kVectors points at once
// (points[0, that)), values only, into poses[point][log] (flat): points 2v
// and 2v + 1 in the two lanes of vector v. Every lane is an independent
// chain of steps; one alone waits on its heading rotation every step.
template <int kVectors>
void IntegrateValuesOf(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const double* const* points,
                       Pose2T<double>* poses) {
  constexpr int kLanes = 2;
  const size_t num_distinct = logs.distinct.size();
  // tables[v * num_distinct + k]: distinct increment k at vector v's points.
  std::vector<ArcIncrement<Lanes2>> tables(kVectors * num_distinct);
  for (int p = 0; p < kVectors * kLanes; ++p) {
    const double* errors = points[p];
    const WheelScales<double> scales =
        WheelScalesFromErrors(nominal,
                              errors[kWheelbaseRatio],
                              errors[kDiameterRatio],
                              errors[kScale]);
    const int lane = p % kLanes;
    ArcIncrement<Lanes2>* table = &tables[(p / kLanes) * num_distinct];
    for (size_t k = 0; k < num_distinct; ++k) {
      const ArcIncrement<double> inc =
          MakeArcIncrement(scales.left_m_per_count * logs.distinct[k].left,
                           scales.right_m_per_count * logs.distinct[k].right,
                           scales.wheelbase_m);
      // The fields the steps read (MidHeadingOf, AdvanceArcState).
      table[k].chord_m.v[lane] = inc.chord_m;
      table[k].dtheta_rad.v[lane] = inc.dtheta_rad;
      table[k].cos_half.v[lane] = inc.cos_half;
      table[k].sin_half.v[lane] = inc.sin_half;
    }
  }
  for (size_t j = 0; j < logs.num_logs(); ++j) {
    // IntegrateIncrements' steps, the increments' parts looked up.
    ArcState<Lanes2> states[kVectors];
    for (ArcState<Lanes2>& state : states) {
      state = MakeArcState(Pose2T<Lanes2>());
    }
    for (size_t i = logs.begin[j]; i < logs.begin[j + 1]; ++i) {
      const size_t k = logs.of_sample[i];
      for (int v = 0; v < kVectors; ++v) {
        StepArcState(tables[v * num_distinct + k], &states[v]);
      }
    }
    for (int p = 0; p < kVectors * kLanes; ++p) {
      const Pose2T<Lanes2>& pose = states[p / kLanes].pose;
      poses[p * logs.num_logs() + j] = {
          pose.x_m[p % kLanes], pose.y_m[p % kLanes], pose.yaw_rad[p % kLanes]};
    }
  }
}

// The template's steps of every log of 'logs' at one point, values only,
// two logs at a time in the lanes of one register (over their common
// length, then each one's rest), into poses[log].
void IntegrateValuesOfLogPairs(const IndexedLogs& logs,
                               const RobotParams& nominal,
                               const double* errors,
                               Pose2T<double>* poses) {
  const WheelScales<double> scales = WheelScalesFromErrors(
      nominal, errors[kWheelbaseRatio], errors[kDiameterRatio], errors[kScale]);
  std::vector<ArcIncrement<double>> table(logs.distinct.size());
  for (size_t k = 0; k < table.size(); ++k) {
    table[k] =
        MakeArcIncrement(scales.left_m_per_count * logs.distinct[k].left,
                         scales.right_m_per_count * logs.distinct[k].right,
                         scales.wheelbase_m);
  }
  const auto finish = [&](ArcState<double> state, size_t j, size_t from) {
    for (size_t i = from; i < logs.begin[j + 1]; ++i) {
      StepArcState(table[logs.of_sample[i]], &state);
    }
    poses[j] = state.pose;
  };
  size_t j = 0;
  for (; j + 1 < logs.num_logs(); j += 2) {
    const size_t a = logs.begin[j], b = logs.begin[j + 1];
    const size_t common = std::min(b - a, logs.begin[j + 2] - b);
    ArcState<Lanes2> lanes = MakeArcState(Pose2T<Lanes2>());
    for (size_t i = 0; i < common; ++i) {
      const ArcIncrement<double>& in_a = table[logs.of_sample[a + i]];
      const ArcIncrement<double>& in_b = table[logs.of_sample[b + i]];
      ArcIncrement<Lanes2> inc;
      inc.chord_m = Lanes2(in_a.chord_m, in_b.chord_m);
      inc.dtheta_rad = Lanes2(in_a.dtheta_rad, in_b.dtheta_rad);
      inc.cos_half = Lanes2(in_a.cos_half, in_b.cos_half);
      inc.sin_half = Lanes2(in_a.sin_half, in_b.sin_half);
      StepArcState(inc, &lanes);
    }
    for (int lane = 0; lane < 2; ++lane) {
      ArcState<double> state;
      state.pose = {
          lanes.pose.x_m[lane], lanes.pose.y_m[lane], lanes.pose.yaw_rad[lane]};
      state.cos_yaw = lanes.cos_yaw[lane];
      state.sin_yaw = lanes.sin_yaw[lane];
      state.steps_since_resync = lanes.steps_since_resync;
      finish(state, j + size_t(lane), (lane == 0 ? a : b) + common);
    }
  }
  if (j < logs.num_logs()) {
    finish(MakeArcState(Pose2T<double>()), j, logs.begin[j]);
  }
}

// The values of every log at every point of 'points': four points at a time
// (IntegrateValuesOf), the rest one by one with the logs in pairs.
void IntegrateValuesAt(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const std::vector<const double*>& points,
                       std::vector<Pose2T<double>>* poses) {
  constexpr int kPoints = 4;  // Two vectors of two lanes.
  poses->resize(points.size() * logs.num_logs());
  size_t first = 0;
  for (; first + kPoints <= points.size(); first += kPoints) {
    IntegrateValuesOf<2>(
        logs, nominal, &points[first], &(*poses)[first * logs.num_logs()]);
  }
  for (; first < points.size(); ++first) {
    IntegrateValuesOfLogPairs(
        logs, nominal, points[first], &(*poses)[first * logs.num_logs()]);
  }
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

IndexedLogs IndexLogs(const std::vector<IncrementsPtr>& logs) {
  IndexedLogs indexed;
  indexed.begin.push_back(0);
  for (const IncrementsPtr& log : logs) {
    CHECK(log != nullptr);
    indexed.begin.push_back(indexed.begin.back() + log->size());
  }
  indexed.of_sample.resize(indexed.begin.back());
  // Open addressing on the bit patterns, at most half full (grown with the
  // distinct increments, which are usually far fewer than the samples):
  // equal bits are equal steps (the same template arithmetic on the same
  // inputs).
  constexpr uint32_t kEmpty = ~uint32_t(0);
  std::vector<uint32_t> slots;
  const auto find_slot = [&](uint64_t left, uint64_t right) {
    const size_t mask = slots.size() - 1;
    size_t slot = HashIncrement(left, right) & mask;
    while (slots[slot] != kEmpty &&
           !(Bits(indexed.distinct[slots[slot]].left) == left &&
             Bits(indexed.distinct[slots[slot]].right) == right)) {
      slot = (slot + 1) & mask;
    }
    return slot;
  };
  const auto grow = [&](size_t capacity) {
    slots.assign(capacity, kEmpty);
    for (size_t k = 0; k < indexed.distinct.size(); ++k) {
      const CountIncrement& d = indexed.distinct[k];
      slots[find_slot(Bits(d.left), Bits(d.right))] = uint32_t(k);
    }
  };
  grow(256);
  size_t sample = 0;
  for (const IncrementsPtr& log : logs) {
    for (const CountIncrement& inc : *log) {
      const uint64_t left = Bits(inc.left);
      const uint64_t right = Bits(inc.right);
      size_t slot = find_slot(left, right);
      if (slots[slot] == kEmpty) {
        slots[slot] = uint32_t(indexed.distinct.size());
        indexed.distinct.push_back(inc);
        if (2 * indexed.distinct.size() > slots.size()) {
          grow(2 * slots.size());
          slot = find_slot(left, right);
        }
      }
      indexed.of_sample[sample++] = slots[slot];
    }
  }
  return indexed;
}

void IntegrateWithJacobian(const IndexedLogs& logs,
                           const RobotParams& nominal,
                           const double* errors,
                           std::vector<Pose2T<SegmentPrediction::Jet>>* poses) {
  std::vector<JacobianIncrement> table;
  MakeJacobianTable(logs.distinct, nominal, errors, &table);
  poses->resize(logs.num_logs());
  const auto finish = [&](JacobianLane<double> lane, size_t j, size_t from) {
    for (size_t i = from; i < logs.begin[j + 1]; ++i) {
      StepLane(table[logs.of_sample[i]], &lane);
    }
    (*poses)[j] = LanePose(lane, errors);
  };
  // Two logs in lockstep over their common length, then each one's rest.
  size_t j = 0;
  for (; j + 1 < logs.num_logs(); j += 2) {
    const size_t a = logs.begin[j], b = logs.begin[j + 1];
    const size_t common = std::min(b - a, logs.begin[j + 2] - b);
    JacobianLane<Lanes2> lanes;
    for (size_t i = 0; i < common; ++i) {
      StepLanes(
          table[logs.of_sample[a + i]], table[logs.of_sample[b + i]], &lanes);
    }
    finish(SplitLane(lanes, 0), j, a + common);
    finish(SplitLane(lanes, 1), j + 1, b + common);
  }
  if (j < logs.num_logs()) finish(JacobianLane<double>(), j, logs.begin[j]);
}

Pose2T<SegmentPrediction::Jet> IntegrateWithJacobian(
    const std::vector<CountIncrement>& increments,
    const RobotParams& nominal,
    const double* errors) {
  std::vector<Pose2T<SegmentPrediction::Jet>> poses;
  IntegrateWithJacobian(
      IndexLogs(
          {std::make_shared<const std::vector<CountIncrement>>(increments)}),
      nominal,
      errors,
      &poses);
  return poses.front();
}

SegmentPredictions::SegmentPredictions(std::vector<IncrementsPtr> logs,
                                       const RobotParams& nominal,
                                       const double* errors)
    : logs_(std::move(logs)),
      nominal_(nominal),
      indexed_(IndexLogs(logs_)),
      errors_(errors),
      predictions_(logs_.size()) {
  CHECK(errors_ != nullptr);
}

void SegmentPredictions::PrepareForEvaluation(bool /*evaluate_jacobians*/,
                                              bool new_evaluation_point) {
  // Problem::Evaluate calls always say "new point"; the refinement evaluates
  // the Jacobian and the raw residuals at one point in turn.
  const auto is_at = [this](const double* point) {
    return std::equal(errors_, errors_ + kNumErrorParams, point);
  };
  if (has_value_ && (!new_evaluation_point || is_at(last_errors_))) return;
  if (has_previous_ && is_at(previous_errors_)) {
    // Back at the point before (a solve's answer after a rejected step).
    std::swap(poses_, previous_poses_);
    std::swap(last_errors_, previous_errors_);
  } else {
    if (has_value_) {
      std::swap(poses_, previous_poses_);
      std::copy(last_errors_, last_errors_ + kNumErrorParams, previous_errors_);
      has_previous_ = true;
    }
    std::copy(errors_, errors_ + kNumErrorParams, last_errors_);
    IntegrateWithJacobian(indexed_, nominal_, errors_, &poses_);
    ++num_passes_;
  }
  for (size_t i = 0; i < logs_.size(); ++i) {
    predictions_[i].T_b0_b1 = poses_[i];
  }
  has_value_ = true;
}

void SegmentPredictions::IntegrateValues(
    const double* errors, std::vector<Pose2T<double>>* poses) const {
  IntegrateValuesAt(indexed_, nominal_, {errors}, poses);
}

void SegmentPredictions::IntegrateScreenLogs(
    const std::vector<const double*>& points,
    std::vector<Pose2T<double>>* poses,
    std::vector<double>* bounds_m) {
  if (screen_logs_.empty()) {
    const double unit[kNumErrorParams] = {1.0, 1.0, 1.0};
    const double max_factor =
        kMaxScreenArcError_m / ScreenBoundScale(nominal_, unit);
    std::vector<IncrementsPtr> arcs;
    for (const IncrementsPtr& log : logs_) {
      screen_logs_.push_back(CompressForScreen(*log, max_factor));
      arcs.push_back(std::make_shared<const std::vector<CountIncrement>>(
          screen_logs_.back().arcs));
    }
    // The turns' samples repeat (kept one by one, and alike across runs).
    indexed_screen_logs_ = IndexLogs(arcs);
  }
  IntegrateValuesAt(indexed_screen_logs_, nominal_, points, poses);
  bounds_m->resize(points.size() * logs_.size());
  for (size_t p = 0; p < points.size(); ++p) {
    const double scale = ScreenBoundScale(nominal_, points[p]);
    for (size_t i = 0; i < logs_.size(); ++i) {
      (*bounds_m)[p * logs_.size() + i] = scale * screen_logs_[i].bound_counts2;
    }
  }
}

const SegmentPrediction* SegmentPredictions::prediction(int log) const {
  CHECK_GE(log, 0);
  CHECK_LT(size_t(log), predictions_.size());
  return &predictions_[size_t(log)];
}

}  // namespace odocal::internal
