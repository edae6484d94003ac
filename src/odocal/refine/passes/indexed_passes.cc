#include "odocal/refine/passes/indexed_passes.h"

#include <algorithm>
#include <cstring>
#include <memory>

#include "glog/logging.h"
#include "odocal/refine/passes/lane_runner.h"
#include "odocal/refine/passes/lanes.h"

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

// The E_b column as sums (indexed_passes.h): at fixed wheel arcs every
// half-turn h, and so every heading along the path, scales as 1 / E_b, so
//   d(x, y) / dE_b = -(1 / E_b) sum_k (a_k cos phi_k - phi_k dy_k,
//                                      a_k sin phi_k + phi_k dx_k),
// phi_k = theta_k + h_k the step's mid heading, (dx_k, dy_k) its chord
// vector, a_k = ds_k sinc'(h_k) h_k; and d theta / dE_b = -theta / E_b.
template <typename T>
struct WheelbaseSums {
  T x = T(0.0);
  T y = T(0.0);
};

// Adds step 'inc' from heading 'yaw' (before the step) and mid heading 'mid'
// to 's'; a and half are the step's a_k and h_k.
template <typename T>
void StepWheelbaseSums(const ArcIncrement<T>& inc,
                       const MidHeading<T>& mid,
                       const T& yaw,
                       const T& a,
                       const T& half,
                       WheelbaseSums<T>* s) {
  const T phi = yaw + half;
  const T dx = inc.chord_m * mid.cos_mid;
  const T dy = inc.chord_m * mid.sin_mid;
  s->x += a * mid.cos_mid - phi * dy;
  s->y += a * mid.sin_mid + phi * dx;
}

// A distinct increment's step fields, its a_k and h_k (WheelbaseSums), and
// how its chord and half-turn move with E_d.
struct alignas(64) JacobianIncrement {
  StepFields arc;
  double a_b, half, d_chord_d, d_half_d;
};
static_assert(sizeof(JacobianIncrement) == 8 * sizeof(double));

uint64_t Bits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

// The slot of an increment's bit patterns in a table of 2^(64 - shift) slots:
// the top bits of a multiplicative (Fibonacci) hash, which depend on every
// bit of the key (a double's low mantissa bits are zero for small counts).
uint64_t HashIncrement(uint64_t left_bits, uint64_t right_bits, int shift) {
  return ((left_bits ^ (right_bits * 0x9e3779b97f4a7c15ULL)) *
          0xff51afd7ed558ccdULL) >>
         shift;
}

// The table of the distinct increments at 'errors' (distinct.size()
// entries).
void MakeJacobianTable(const std::vector<CountIncrement>& distinct,
                       const RobotParams& nominal,
                       const double* errors,
                       JacobianIncrement* table) {
  const WheelScales<double> scales = WheelScalesAt(nominal, errors);
  const WheelScaleSlopes by_d =
      WheelScalesByDiameterRatio(scales, errors[kDiameterRatio]);
  const double half_d_per_count = 0.5 / scales.wheelbase_m;
  for (size_t k = 0; k < distinct.size(); ++k) {
    const CountIncrement& inc = distinct[k];
    JacobianIncrement& entry = table[k];
    const ArcIncrement<double> arc = MakeArcIncrement(scales, inc);
    entry.arc = StepFieldsOf(arc);
    const double d_sinc =
        SincDerivative(arc.half_rad, arc.cos_half, arc.sinc_half);
    entry.a_b = arc.ds_m * d_sinc * arc.half_rad;
    entry.half = arc.half_rad;
    // d chord = d ds sinc(h) + ds sinc'(h) d h.
    const double right_d = by_d.right_m_per_count * inc.right;
    const double left_d = by_d.left_m_per_count * inc.left;
    const double d_ds_d = 0.5 * (right_d + left_d);
    entry.d_half_d = half_d_per_count * (right_d - left_d);
    entry.d_chord_d =
        d_ds_d * arc.sinc_half + arc.ds_m * d_sinc * entry.d_half_d;
  }
}

// One log's integration so far (N logs' with T = Lanes<N>): the template's
// state, the E_b sums and d/dE_d.
template <typename T>
struct JacobianLane {
  ArcState<T> state = MakeArcState(Pose2T<T>());
  WheelbaseSums<T> by_b;
  PoseDerivative<T> by_d;
};

template <typename T>
void StepLane(const ArcIncrement<T>& arc,
              const T& a_b,
              const T& half,
              const T& d_chord_d,
              const T& d_half_d,
              JacobianLane<T>* lane) {
  const MidHeading<T> mid = MidHeadingOf(arc, lane->state);
  StepWheelbaseSums(arc, mid, lane->state.pose.yaw_rad, a_b, half, &lane->by_b);
  StepDerivative(arc, mid, d_chord_d, d_half_d, &lane->by_d);
  AdvanceArcState(arc, mid, &lane->state);
}

// Steps N logs at once, distinct increment k[i] in lane i.
template <int N>
void StepLanes(const JacobianIncrement* table,
               const uint32_t* k,
               JacobianLane<Lanes<N>>* lanes) {
  const double* rows[N];
  for (int i = 0; i < N; ++i) rows[i] = &table[k[i]].arc.chord_m;
  Lanes<N> f[8];
  LoadLanes<N, 8>(rows, f);
  StepLane(ArcOfFields(f), f[4], f[5], f[6], f[7], lanes);
}

template <int N>
ArcState<Lanes<N>>& StateOf(JacobianLane<Lanes<N>>& lanes) {
  return lanes.state;
}

template <int N>
JacobianLane<double> LaneOf(const JacobianLane<Lanes<N>>& lanes, int i) {
  JacobianLane<double> lane;
  lane.state = LaneOf(lanes.state, i);
  lane.by_b = {lanes.by_b.x[i], lanes.by_b.y[i]};
  lane.by_d = {lanes.by_d.x[i], lanes.by_d.y[i], lanes.by_d.yaw[i]};
  return lane;
}

template <int N>
void ResetLane(JacobianLane<Lanes<N>>* lanes, int i) {
  ResetLane(&lanes->state, i);
  lanes->by_b.x.v[i] = lanes->by_b.y.v[i] = 0.0;
  lanes->by_d.x.v[i] = lanes->by_d.y.v[i] = lanes->by_d.yaw.v[i] = 0.0;
}

template <int N>
void ResyncLane(JacobianLane<Lanes<N>>* lanes, int i) {
  ResyncLane(&lanes->state, i);
}

// The lane's pose with d/d[E_b, E_d, E_s].
Pose2T<ErrorJet> LanePose(const JacobianLane<double>& lane,
                          const double* errors) {
  const double e_b = errors[kWheelbaseRatio];
  const double e_s = errors[kScale];
  using Jet = ErrorJet;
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
  const WheelbaseSums<double>& b = lane.by_b;
  const PoseDerivative<double>& d = lane.by_d;
  return {with_derivatives(pose.x_m, -b.x / e_b, d.x, 1.0),
          with_derivatives(pose.y_m, -b.y / e_b, d.y, 1.0),
          with_derivatives(pose.yaw_rad, -pose.yaw_rad / e_b, d.yaw, 0.0)};
}

// IntegrateWithJacobian with N logs a register.
template <int N>
void IntegrateWithJacobianWith(const IndexedLogs& logs,
                               const JacobianIncrement* table,
                               const double* errors,
                               Pose2T<ErrorJet>* poses) {
  RunInLanes<N, JacobianLane<Lanes<N>>>(
      logs,
      [&](const uint32_t* k, JacobianLane<Lanes<N>>* lanes) {
        StepLanes<N>(table, k, lanes);
      },
      [&](size_t j, const JacobianLane<double>& lane) {
        poses[j] = LanePose(lane, errors);
      });
}

#ifdef ODOCAL_FOUR_LANES
// 'flatten' compiles everything the pass calls into it for AVX2 (inline
// code only: no function compiled for AVX2 is visible elsewhere).
__attribute__((target("avx2"), flatten)) void IntegrateWithJacobianAvx2(
    const IndexedLogs& logs,
    const JacobianIncrement* table,
    const double* errors,
    Pose2T<ErrorJet>* poses) {
  IntegrateWithJacobianWith<4>(logs, table, errors, poses);
}
#endif

}  // namespace

bool UseFourLanes(LaneWidth width) {
#ifdef ODOCAL_FOUR_LANES
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return width == LaneWidth::kWidest && has_avx2;
#else
  (void)width;
  return false;
#endif
}

LaneWidth WidestLaneWidth() {
  return UseFourLanes(LaneWidth::kWidest) ? LaneWidth::kWidest
                                          : LaneWidth::kTwo;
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
  int shift = 0;  // Set by grow(): 64 - log2(slots.size()).
  const auto find_slot = [&](uint64_t left, uint64_t right) {
    const size_t mask = slots.size() - 1;
    size_t slot = HashIncrement(left, right, shift);
    while (slots[slot] != kEmpty &&
           !(Bits(indexed.distinct[slots[slot]].left) == left &&
             Bits(indexed.distinct[slots[slot]].right) == right)) {
      slot = (slot + 1) & mask;
    }
    return slot;
  };
  const auto grow = [&](size_t capacity) {
    DCHECK_EQ(capacity & (capacity - 1), 0u);
    slots.assign(capacity, kEmpty);
    shift = 64 - __builtin_ctzll(capacity);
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
                           std::vector<Pose2T<ErrorJet>>* poses,
                           LaneWidth width) {
  std::vector<JacobianIncrement> once;
  JacobianIncrement* const table = PassTable(logs.distinct.size(), &once);
  MakeJacobianTable(logs.distinct, nominal, errors, table);
  poses->resize(logs.num_logs());
  if (UseFourLanes(width)) {  // Never without ODOCAL_FOUR_LANES.
#ifdef ODOCAL_FOUR_LANES
    IntegrateWithJacobianAvx2(logs, table, errors, poses->data());
    return;
#endif
  }
  IntegrateWithJacobianWith<2>(logs, table, errors, poses->data());
}

Pose2T<ErrorJet> IntegrateWithJacobian(
    const std::vector<CountIncrement>& increments,
    const RobotParams& nominal,
    const double* errors) {
  std::vector<Pose2T<ErrorJet>> poses;
  IntegrateWithJacobian(
      IndexLogs(
          {std::make_shared<const std::vector<CountIncrement>>(increments)}),
      nominal,
      errors,
      &poses);
  return poses.front();
}
}  // namespace odocal::internal
