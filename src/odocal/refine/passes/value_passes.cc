// The value passes of indexed_passes.h (IntegrateValuesAt): grid points or
// logs in the lanes of one register.
#include <vector>

#include "odocal/refine/passes/indexed_passes.h"
#include "odocal/refine/passes/lane_runner.h"
#include "odocal/refine/passes/lanes.h"
#include "odocal/refine/passes/screen.h"

namespace odocal::internal {
namespace {

// Registers per pass of IntegrateValuesOfPoints: kVectors N grid points a
// pass (four chains: 48 points took 34 us against 45 with two).
constexpr int kVectors = 4;

// The wheel scales of points[0, N) in lanes.
template <int N>
WheelScales<Lanes<N>> ScalesOfPoints(const RobotParams& nominal,
                                     const double* const* points) {
  WheelScales<Lanes<N>> lanes;
  for (int i = 0; i < N; ++i) {
    const WheelScales<double> scales = WheelScalesAt(nominal, points[i]);
    lanes.left_m_per_count.v[i] = scales.left_m_per_count;
    lanes.right_m_per_count.v[i] = scales.right_m_per_count;
    lanes.wheelbase_m.v[i] = scales.wheelbase_m;
  }
  return lanes;
}

// The fields the steps read (MidHeadingOf, AdvanceArcState): those of
// distinct increment k at vector v's points are tables[k * kVectors + v],
// chord, dtheta, cos and sin of the half-turn (ArcOfFields).
template <int N>
struct PointFields {
  Lanes<N> f[4];
};

// The template's steps of every log of 'logs' at kVectors N points at once
// (points[0, kVectors N)), values only, into poses[point][log] (flat):
// points N v + i in lane i of vector v, with 'tables' (kVectors entries per
// distinct increment) as scratch. Every lane is an independent chain of
// steps; one alone waits on its heading rotation every step.
template <int N>
void IntegrateValuesOfPoints(const IndexedLogs& logs,
                             const RobotParams& nominal,
                             const double* const* points,
                             Trigonometry trig,
                             PointFields<N>* tables,
                             Pose2T<double>* poses) {
  const size_t num_distinct = logs.distinct.size();
  using Fields = PointFields<N>;
  for (int v = 0; v < kVectors; ++v) {
    if (trig == Trigonometry::kPolynomial) {
      const WheelScales<Lanes<N>> scales =
          ScalesOfPoints<N>(nominal, points + v * N);
      for (size_t k = 0; k < num_distinct; ++k) {
        const ArcIncrement<Lanes<N>> arc =
            MakeArcIncrement(scales, logs.distinct[k], PolynomialSinCosOf());
        tables[k * kVectors + v] = {
            {arc.chord_m, arc.dtheta_rad, arc.cos_half, arc.sin_half}};
      }
      continue;
    }
    for (int lane = 0; lane < N; ++lane) {
      const WheelScales<double> scales =
          WheelScalesAt(nominal, points[v * N + lane]);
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
  const WheelScales<double> scales = WheelScalesAt(nominal, errors);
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
        MakeArcIncrement(same, logs.distinct[k], PolynomialSinCosOf());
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
  const size_t needed =
      points.size() >= kPointsPerPass ? kVectors * logs.distinct.size() : 0;
  std::vector<PointFields<N>> once;
  PointFields<N>* const tables = PassTable(needed, &once);
  size_t first = 0;
  for (; first + kPointsPerPass <= points.size(); first += kPointsPerPass) {
    IntegrateValuesOfPoints<N>(logs,
                               nominal,
                               &points[first],
                               trig,
                               tables,
                               &poses[first * logs.num_logs()]);
  }
  for (; first < points.size(); ++first) {
    IntegrateValuesOfLogs<N>(
        logs, nominal, points[first], trig, &poses[first * logs.num_logs()]);
  }
}

#ifdef ODOCAL_FOUR_LANES
// 'flatten' compiles everything the pass calls into it for AVX2 (inline
// code only: no function compiled for AVX2 is visible elsewhere).
__attribute__((target("avx2"), flatten)) void IntegrateValuesAtAvx2(
    const IndexedLogs& logs,
    const RobotParams& nominal,
    const std::vector<const double*>& points,
    Trigonometry trig,
    Pose2T<double>* poses) {
  IntegrateValuesAtWith<4>(logs, nominal, points, trig, poses);
}

#endif

}  // namespace

void IntegrateValuesAt(const IndexedLogs& logs,
                       const RobotParams& nominal,
                       const std::vector<const double*>& points,
                       std::vector<Pose2T<double>>* poses,
                       LaneWidth width,
                       Trigonometry trig) {
  poses->resize(points.size() * logs.num_logs());
  if (UseFourLanes(width)) {  // Never without ODOCAL_FOUR_LANES.
#ifdef ODOCAL_FOUR_LANES
    IntegrateValuesAtAvx2(logs, nominal, points, trig, poses->data());
    return;
#endif
  }
  IntegrateValuesAtWith<2>(logs, nominal, points, trig, poses->data());
}

}  // namespace odocal::internal
