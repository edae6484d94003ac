#include "odocal/refine/indexed_passes.h"

#include <algorithm>
#include <cstring>
#include <memory>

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

// The fields of two increments that a step reads (MidHeadingOf,
// AdvanceArcState), 'a' in lane 0 and 'b' in lane 1.
ArcIncrement<Lanes2> PairOf(const ArcIncrement<double>& a,
                            const ArcIncrement<double>& b) {
  ArcIncrement<Lanes2> pair;
  pair.chord_m = Lanes2(a.chord_m, b.chord_m);
  pair.dtheta_rad = Lanes2(a.dtheta_rad, b.dtheta_rad);
  pair.cos_half = Lanes2(a.cos_half, b.cos_half);
  pair.sin_half = Lanes2(a.sin_half, b.sin_half);
  return pair;
}

// Lane 'i' of 'lanes' as a state of its own.
ArcState<double> LaneOf(const ArcState<Lanes2>& lanes, int i) {
  ArcState<double> state;
  state.pose = {lanes.pose.x_m[i], lanes.pose.y_m[i], lanes.pose.yaw_rad[i]};
  state.cos_yaw = lanes.cos_yaw[i];
  state.sin_yaw = lanes.sin_yaw[i];
  state.steps_since_resync = lanes.steps_since_resync;
  return state;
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
    entry.arc = MakeArcIncrement(scales, inc);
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
  StepLane(PairOf(a.arc, b.arc),
           Lanes2(a.d_chord_b, b.d_chord_b),
           Lanes2(a.d_half_b, b.d_half_b),
           Lanes2(a.d_chord_d, b.d_chord_d),
           Lanes2(a.d_half_d, b.d_half_d),
           lanes);
}

// Lane 'i' of 'lanes' as a lane of its own.
JacobianLane<double> LaneOf(const JacobianLane<Lanes2>& lanes, int i) {
  JacobianLane<double> lane;
  lane.state = LaneOf(lanes.state, i);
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

// Runs every log of 'logs' through 'Single' states: logs 2m and 2m + 1 in
// the two lanes of one 'Pair' over their common length (two chains of steps
// that overlap in the CPU), then each one's rest alone, and an odd last log
// alone. step(k, &single) and step_pair(k_a, k_b, &pair) take the step of
// distinct increment k (k_a in lane 0, k_b in lane 1); done(j, single) gets
// log j's final state.
template <typename Single,
          typename Pair,
          typename Step,
          typename StepPair,
          typename Done>
void RunInLogPairs(const IndexedLogs& logs,
                   const Step& step,
                   const StepPair& step_pair,
                   const Done& done) {
  const auto finish = [&](Single single, size_t j, size_t from) {
    for (size_t i = from; i < logs.begin[j + 1]; ++i) {
      step(logs.of_sample[i], &single);
    }
    done(j, single);
  };
  size_t j = 0;
  for (; j + 1 < logs.num_logs(); j += 2) {
    const size_t a = logs.begin[j], b = logs.begin[j + 1];
    const size_t common = std::min(b - a, logs.begin[j + 2] - b);
    Pair pair;
    for (size_t i = 0; i < common; ++i) {
      step_pair(logs.of_sample[a + i], logs.of_sample[b + i], &pair);
    }
    finish(LaneOf(pair, 0), j, a + common);
    finish(LaneOf(pair, 1), j + 1, b + common);
  }
  if (j < logs.num_logs()) finish(Single(), j, logs.begin[j]);
}

// Grid points per pass of IntegrateValuesOfPoints: two registers of two
// lanes.
constexpr int kVectors = 2;
constexpr int kPointsPerPass = 2 * kVectors;

// The template's steps of every log of 'logs' at kPointsPerPass points at
// once (points[0, kPointsPerPass)), values only, into poses[point][log]
// (flat): points 2v and 2v + 1 in the two lanes of vector v. Every lane is
// an independent chain of steps; one alone waits on its heading rotation
// every step.
void IntegrateValuesOfPoints(const IndexedLogs& logs,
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
          MakeArcIncrement(scales, logs.distinct[k]);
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
    table[k] = MakeArcIncrement(scales, logs.distinct[k]);
  }
  RunInLogPairs<ArcState<double>, ArcState<Lanes2>>(
      logs,
      [&](uint32_t k, ArcState<double>* state) {
        StepArcState(table[k], state);
      },
      [&](uint32_t k_a, uint32_t k_b, ArcState<Lanes2>* pair) {
        StepArcState(PairOf(table[k_a], table[k_b]), pair);
      },
      [&](size_t j, const ArcState<double>& state) { poses[j] = state.pose; });
}

}  // namespace

// The values of every log at every point of 'points': kPointsPerPass at a
// time (IntegrateValuesOfPoints), the rest one by one with the logs in
// pairs.
void IntegrateValuesAt(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const std::vector<const double*>& points,
                       std::vector<Pose2T<double>>* poses) {
  poses->resize(points.size() * logs.num_logs());
  size_t first = 0;
  for (; first + kPointsPerPass <= points.size(); first += kPointsPerPass) {
    IntegrateValuesOfPoints(
        logs, nominal, &points[first], &(*poses)[first * logs.num_logs()]);
  }
  for (; first < points.size(); ++first) {
    IntegrateValuesOfLogPairs(
        logs, nominal, points[first], &(*poses)[first * logs.num_logs()]);
  }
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
  RunInLogPairs<JacobianLane<double>, JacobianLane<Lanes2>>(
      logs,
      [&](uint32_t k, JacobianLane<double>* lane) { StepLane(table[k], lane); },
      [&](uint32_t k_a, uint32_t k_b, JacobianLane<Lanes2>* pair) {
        StepLanes(table[k_a], table[k_b], pair);
      },
      [&](size_t j, const JacobianLane<double>& lane) {
        (*poses)[j] = LanePose(lane, errors);
      });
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
}  // namespace odocal::internal
