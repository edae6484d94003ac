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

// What a step reads of its increment (MidHeadingOf, AdvanceArcState), in
// the order the lanes load it (LoadTransposed, N fields at a time).
struct alignas(32) StepFields {
  double chord_m, dtheta_rad, cos_half, sin_half;
};
static_assert(sizeof(StepFields) == 4 * sizeof(double));

StepFields StepFieldsOf(const ArcIncrement<double>& inc) {
  return {inc.chord_m, inc.dtheta_rad, inc.cos_half, inc.sin_half};
}

// A distinct increment's step fields and how its chord and half-turn move
// with E_b and E_d (d ds / dE_b = 0).
struct alignas(64) JacobianIncrement {
  StepFields arc;
  double d_chord_b, d_half_b, d_chord_d, d_half_d;
};
static_assert(sizeof(JacobianIncrement) == 8 * sizeof(double));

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

// The state of N logs in lockstep (ArcState, or JacobianLane below, of
// Lanes<N>): lane i as a state of its own, reset to the start, and its
// heading resynchronised as the template's AdvanceArcState does every
// kArcStateResyncSteps steps of its own log.
template <int N>
ArcState<Lanes<N>>& StateOf(ArcState<Lanes<N>>& lanes) {
  return lanes;
}

template <int N>
ArcState<double> LaneOf(const ArcState<Lanes<N>>& lanes, int i) {
  ArcState<double> state;
  state.pose = {lanes.pose.x_m[i], lanes.pose.y_m[i], lanes.pose.yaw_rad[i]};
  state.cos_yaw = lanes.cos_yaw[i];
  state.sin_yaw = lanes.sin_yaw[i];
  return state;
}

template <int N>
void ResetLane(ArcState<Lanes<N>>* lanes, int i) {
  const ArcState<double> start = MakeArcState(Pose2T<double>());
  lanes->pose.x_m.v[i] = start.pose.x_m;
  lanes->pose.y_m.v[i] = start.pose.y_m;
  lanes->pose.yaw_rad.v[i] = start.pose.yaw_rad;
  lanes->cos_yaw.v[i] = start.cos_yaw;
  lanes->sin_yaw.v[i] = start.sin_yaw;
}

template <int N>
void ResyncLane(ArcState<Lanes<N>>* lanes, int i) {
  double sin_yaw, cos_yaw;
  SinCos(lanes->pose.yaw_rad[i], &sin_yaw, &cos_yaw);
  lanes->sin_yaw.v[i] = sin_yaw;
  lanes->cos_yaw.v[i] = cos_yaw;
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
    const ArcIncrement<double> arc = MakeArcIncrement(scales, inc);
    entry.arc = StepFieldsOf(arc);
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

// Fields [0, M) of rows[0, N), field f of row i in lane i of fields[f]:
// M / N transpositions of N x N.
template <int N, int M>
void LoadLanes(const double* const* rows, Lanes<N>* fields) {
  static_assert(M % N == 0);
  for (int f = 0; f < M; f += N) {
    const double* at[N];
    for (int i = 0; i < N; ++i) at[i] = rows[i] + f;
    LoadTransposed(at, fields + f);
  }
}

// A step's fields in lanes.
template <int N>
ArcIncrement<Lanes<N>> ArcOfFields(const Lanes<N>* fields) {
  ArcIncrement<Lanes<N>> arc;
  arc.chord_m = fields[0];
  arc.dtheta_rad = fields[1];
  arc.cos_half = fields[2];
  arc.sin_half = fields[3];
  return arc;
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
  const auto of = [i](const PoseDerivative<Lanes<N>>& d) {
    return PoseDerivative<double>{d.x[i], d.y[i], d.yaw[i]};
  };
  lane.by_b = of(lanes.by_b);
  lane.by_d = of(lanes.by_d);
  return lane;
}

template <int N>
void ResetLane(JacobianLane<Lanes<N>>* lanes, int i) {
  ResetLane(&lanes->state, i);
  for (PoseDerivative<Lanes<N>>* d : {&lanes->by_b, &lanes->by_d}) {
    d->x.v[i] = d->y.v[i] = d->yaw.v[i] = 0.0;
  }
}

template <int N>
void ResyncLane(JacobianLane<Lanes<N>>* lanes, int i) {
  ResyncLane(&lanes->state, i);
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

// Runs every log of 'logs' through the N lanes of one 'State' (of
// Lanes<N>): each lane integrates one log from the origin and, when that
// log ends, takes the next one, so all lanes stay busy until fewer than N
// logs are left; lanes without a log step distinct increment 0 and are
// ignored. The template's shared resync counter is kept from firing: each
// lane is resynchronised after every kArcStateResyncSteps steps of its own
// log (ResyncLane), where a pass of that log alone resyncs. The steps run in
// chunks that end where some lane resyncs or ends. step(k, &state) takes
// one step of distinct increment k[i] in lane i; done(j, single) gets log
// j's final state (LaneOf).
template <int N, typename State, typename Step, typename Done>
void RunInLanes(const IndexedLogs& logs, const Step& step, const Done& done) {
  constexpr int kNeverResync = -(1 << 30);
  static const uint32_t kIdle[kArcStateResyncSteps] = {};
  State lanes;
  const uint32_t* cursor[N];
  size_t remaining[N], log_of[N];
  int until_resync[N];
  bool busy[N];
  size_t next_log = 0;
  const auto take_next_log = [&](int i) {
    ResetLane(&lanes, i);
    for (; next_log < logs.num_logs(); ++next_log) {
      const size_t begin = logs.begin[next_log];
      if (logs.begin[next_log + 1] == begin) {
        done(next_log, LaneOf(lanes, i));  // An empty log: the origin.
        continue;
      }
      busy[i] = true;
      log_of[i] = next_log;
      cursor[i] = &logs.of_sample[begin];
      remaining[i] = logs.begin[next_log + 1] - begin;
      until_resync[i] = kArcStateResyncSteps;
      ++next_log;
      return;
    }
    busy[i] = false;
    cursor[i] = kIdle;
  };
  for (int i = 0; i < N; ++i) take_next_log(i);
  while (true) {
    size_t n = kArcStateResyncSteps;
    bool any_busy = false;
    for (int i = 0; i < N; ++i) {
      if (!busy[i]) continue;
      any_busy = true;
      n = std::min({n, remaining[i], size_t(until_resync[i])});
    }
    if (!any_busy) return;
    StateOf(lanes).steps_since_resync = kNeverResync;
    // The chunk on copies that the compiler can keep in registers ('lanes'
    // is addressed lane by lane above and below).
    State chunk = lanes;
    const uint32_t* at[N];
    std::copy(cursor, cursor + N, at);
    for (size_t s = 0; s < n; ++s) {
      uint32_t k[N];
      for (int i = 0; i < N; ++i) k[i] = at[i][s];
      step(k, &chunk);
    }
    lanes = chunk;
    for (int i = 0; i < N; ++i) {
      if (!busy[i]) continue;
      cursor[i] += n;
      remaining[i] -= n;
      until_resync[i] -= int(n);
      if (until_resync[i] == 0) {
        ResyncLane(&lanes, i);
        until_resync[i] = kArcStateResyncSteps;
      }
      if (remaining[i] == 0) {
        done(log_of[i], LaneOf(lanes, i));
        take_next_log(i);
      }
    }
  }
}

// Registers per pass of IntegrateValuesOfPoints: 2 N grid points a pass.
constexpr int kVectors = 2;

// The wheel scales of points[0, N) in lanes.
template <int N>
WheelScales<Lanes<N>> ScalesOfPoints(const RobotParams& nominal,
                                     const double* const* points) {
  WheelScales<Lanes<N>> lanes;
  for (int i = 0; i < N; ++i) {
    const double* errors = points[i];
    const WheelScales<double> scales =
        WheelScalesFromErrors(nominal,
                              errors[kWheelbaseRatio],
                              errors[kDiameterRatio],
                              errors[kScale]);
    lanes.left_m_per_count.v[i] = scales.left_m_per_count;
    lanes.right_m_per_count.v[i] = scales.right_m_per_count;
    lanes.wheelbase_m.v[i] = scales.wheelbase_m;
  }
  return lanes;
}

// MakeArcIncrement(scales, inc) in every lane (the same operations), its
// sin/cos by PolynomialSinCos: one pass of vector operations for N points.
template <int N>
ArcIncrement<Lanes<N>> PolynomialArcIncrement(
    const WheelScales<Lanes<N>>& scales, const CountIncrement& inc) {
  ArcIncrement<Lanes<N>> arc;
  const Lanes<N> d_left = scales.left_m_per_count * Lanes<N>(inc.left);
  const Lanes<N> d_right = scales.right_m_per_count * Lanes<N>(inc.right);
  arc.ds_m = Lanes<N>(0.5) * (d_right + d_left);
  arc.dtheta_rad = (d_right - d_left) / scales.wheelbase_m;
  arc.half_rad = Lanes<N>(0.5) * arc.dtheta_rad;
  PolynomialSinCos(arc.half_rad, &arc.sin_half, &arc.cos_half);
  arc.sinc_half =
      SincFromSinLanes(arc.half_rad, arc.sin_half, kSincTaylorThreshold);
  arc.chord_m = arc.ds_m * arc.sinc_half;
  return arc;
}

// The template's steps of every log of 'logs' at kVectors N points at once
// (points[0, kVectors N)), values only, into poses[point][log] (flat):
// points N v + i in lane i of vector v. Every lane is an independent chain
// of steps; one alone waits on its heading rotation every step.
template <int N>
void IntegrateValuesOfPoints(const IndexedLogs& logs,
                             const RobotParams& nominal,
                             const double* const* points,
                             Trigonometry trig,
                             Pose2T<double>* poses) {
  const size_t num_distinct = logs.distinct.size();
  // The fields the steps read (MidHeadingOf, AdvanceArcState): those of
  // distinct increment k at vector v's points are tables[k * kVectors + v],
  // chord, dtheta, cos and sin of the half-turn (ArcOfFields).
  struct Fields {
    Lanes<N> f[4];
  };
  std::vector<Fields> tables(kVectors * num_distinct);
  for (int v = 0; v < kVectors; ++v) {
    if (trig == Trigonometry::kPolynomial) {
      const WheelScales<Lanes<N>> scales =
          ScalesOfPoints<N>(nominal, points + v * N);
      for (size_t k = 0; k < num_distinct; ++k) {
        const ArcIncrement<Lanes<N>> arc =
            PolynomialArcIncrement(scales, logs.distinct[k]);
        tables[k * kVectors + v] = {
            {arc.chord_m, arc.dtheta_rad, arc.cos_half, arc.sin_half}};
      }
      continue;
    }
    for (int lane = 0; lane < N; ++lane) {
      const double* errors = points[v * N + lane];
      const WheelScales<double> scales =
          WheelScalesFromErrors(nominal,
                                errors[kWheelbaseRatio],
                                errors[kDiameterRatio],
                                errors[kScale]);
      for (size_t k = 0; k < num_distinct; ++k) {
        const StepFields step =
            StepFieldsOf(MakeArcIncrement(scales, logs.distinct[k]));
        Lanes<N>* f = tables[k * kVectors + v].f;
        f[0].v[lane] = step.chord_m;
        f[1].v[lane] = step.dtheta_rad;
        f[2].v[lane] = step.cos_half;
        f[3].v[lane] = step.sin_half;
      }
    }
  }
  for (size_t j = 0; j < logs.num_logs(); ++j) {
    // IntegrateIncrements' steps, the increments' parts looked up; every
    // lane steps the same log, so the shared resync counter is each one's.
    ArcState<Lanes<N>> states[kVectors];
    for (ArcState<Lanes<N>>& state : states) {
      state = MakeArcState(Pose2T<Lanes<N>>());
    }
    for (size_t i = logs.begin[j]; i < logs.begin[j + 1]; ++i) {
      const Fields* at = &tables[logs.of_sample[i] * kVectors];
      for (int v = 0; v < kVectors; ++v) {
        StepArcState(ArcOfFields(at[v].f), &states[v]);
      }
    }
    for (int p = 0; p < kVectors * N; ++p) {
      const Pose2T<Lanes<N>>& pose = states[p / N].pose;
      poses[p * logs.num_logs() + j] = {
          pose.x_m[p % N], pose.y_m[p % N], pose.yaw_rad[p % N]};
    }
  }
}

// The template's steps of every log of 'logs' at one point, values only,
// N logs at a time in the lanes of one register (RunInLanes), into
// poses[log].
template <int N>
void IntegrateValuesOfLogs(const IndexedLogs& logs,
                           const RobotParams& nominal,
                           const double* errors,
                           Trigonometry trig,
                           Pose2T<double>* poses) {
  const WheelScales<double> scales = WheelScalesFromErrors(
      nominal, errors[kWheelbaseRatio], errors[kDiameterRatio], errors[kScale]);
  std::vector<StepFields> table(logs.distinct.size());
  // With kPolynomial: the point in every lane, lane 0 kept (what
  // IntegrateValuesOfPoints makes for it).
  const WheelScales<Lanes<N>> same = {Lanes<N>(scales.left_m_per_count),
                                      Lanes<N>(scales.right_m_per_count),
                                      Lanes<N>(scales.wheelbase_m)};
  for (size_t k = 0; k < table.size(); ++k) {
    if (trig == Trigonometry::kLibm) {
      table[k] = StepFieldsOf(MakeArcIncrement(scales, logs.distinct[k]));
      continue;
    }
    const ArcIncrement<Lanes<N>> arc =
        PolynomialArcIncrement(same, logs.distinct[k]);
    table[k] = {
        arc.chord_m[0], arc.dtheta_rad[0], arc.cos_half[0], arc.sin_half[0]};
  }
  RunInLanes<N, ArcState<Lanes<N>>>(
      logs,
      [&](const uint32_t* k, ArcState<Lanes<N>>* lanes) {
        const double* rows[N];
        for (int i = 0; i < N; ++i) rows[i] = &table[k[i]].chord_m;
        Lanes<N> f[4];
        LoadLanes<N, 4>(rows, f);
        StepArcState(ArcOfFields(f), lanes);
      },
      [&](size_t j, const ArcState<double>& state) { poses[j] = state.pose; });
}

// IntegrateValuesAt with N lanes a register: kVectors N points at a time
// (IntegrateValuesOfPoints), the rest one by one with the logs in lanes.
template <int N>
void IntegrateValuesAtWith(const IndexedLogs& logs,
                           const RobotParams& nominal,
                           const std::vector<const double*>& points,
                           Trigonometry trig,
                           Pose2T<double>* poses) {
  constexpr size_t kPointsPerPass = kVectors * N;
  size_t first = 0;
  for (; first + kPointsPerPass <= points.size(); first += kPointsPerPass) {
    IntegrateValuesOfPoints<N>(
        logs, nominal, &points[first], trig, &poses[first * logs.num_logs()]);
  }
  for (; first < points.size(); ++first) {
    IntegrateValuesOfLogs<N>(
        logs, nominal, points[first], trig, &poses[first * logs.num_logs()]);
  }
}

// IntegrateWithJacobian with N logs a register.
template <int N>
void IntegrateWithJacobianWith(const IndexedLogs& logs,
                               const JacobianIncrement* table,
                               const double* errors,
                               Pose2T<SegmentPrediction::Jet>* poses) {
  RunInLanes<N, JacobianLane<Lanes<N>>>(
      logs,
      [&](const uint32_t* k, JacobianLane<Lanes<N>>* lanes) {
        StepLanes<N>(table, k, lanes);
      },
      [&](size_t j, const JacobianLane<double>& lane) {
        poses[j] = LanePose(lane, errors);
      });
}

// Four lanes (AVX2) where the compiler can target it; the CPU is asked at
// run time. 'flatten' compiles everything the pass calls into it for AVX2
// (inline code only: no function compiled for AVX2 is visible elsewhere).
#if defined(__x86_64__) && defined(__GNUC__)
#define ODOCAL_FOUR_LANES 1
__attribute__((target("avx2"), flatten)) void IntegrateValuesAtAvx2(
    const IndexedLogs& logs,
    const RobotParams& nominal,
    const std::vector<const double*>& points,
    Trigonometry trig,
    Pose2T<double>* poses) {
  IntegrateValuesAtWith<4>(logs, nominal, points, trig, poses);
}

__attribute__((target("avx2"), flatten)) void IntegrateWithJacobianAvx2(
    const IndexedLogs& logs,
    const JacobianIncrement* table,
    const double* errors,
    Pose2T<SegmentPrediction::Jet>* poses) {
  IntegrateWithJacobianWith<4>(logs, table, errors, poses);
}
#endif

bool UseFourLanes(LaneWidth width) {
#ifdef ODOCAL_FOUR_LANES
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return width == LaneWidth::kWidest && has_avx2;
#else
  (void)width;
  return false;
#endif
}

}  // namespace

double PolynomialTrigBound(const WheelScales<double>& scales,
                           double abs_left_counts,
                           double abs_right_counts) {
  return (2.0 * kArcStateResyncSteps + 4.0) * kPolynomialSinCosError * 0.5 *
         (scales.left_m_per_count * abs_left_counts +
          scales.right_m_per_count * abs_right_counts);
}

LaneWidth WidestLaneWidth() {
  return UseFourLanes(LaneWidth::kWidest) ? LaneWidth::kWidest
                                          : LaneWidth::kTwo;
}

void IntegrateValuesAt(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const std::vector<const double*>& points,
                       std::vector<Pose2T<double>>* poses,
                       LaneWidth width,
                       Trigonometry trig) {
  poses->resize(points.size() * logs.num_logs());
#ifdef ODOCAL_FOUR_LANES
  if (UseFourLanes(width)) {
    IntegrateValuesAtAvx2(logs, nominal, points, trig, poses->data());
    return;
  }
#endif
  IntegrateValuesAtWith<2>(logs, nominal, points, trig, poses->data());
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
                           std::vector<Pose2T<SegmentPrediction::Jet>>* poses,
                           LaneWidth width) {
  std::vector<JacobianIncrement> table;
  MakeJacobianTable(logs.distinct, nominal, errors, &table);
  poses->resize(logs.num_logs());
#ifdef ODOCAL_FOUR_LANES
  if (UseFourLanes(width)) {
    IntegrateWithJacobianAvx2(logs, table.data(), errors, poses->data());
    return;
  }
#endif
  IntegrateWithJacobianWith<2>(logs, table.data(), errors, poses->data());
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
