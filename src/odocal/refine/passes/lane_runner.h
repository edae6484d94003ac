// How the indexed passes (indexed_passes.h) run N logs in the lanes of one
// register: the fields a step reads, loaded lane by lane as N x N
// transpositions, the lanes of a state taken apart, and RunInLanes, which
// keeps every lane on a log until fewer than N are left. Internal to the
// two files of the passes (indexed_passes.cc, value_passes.cc).
//
// Units & frames: as indexed_passes.h.
#ifndef ODOCAL_REFINE_PASSES_LANE_RUNNER_H_
#define ODOCAL_REFINE_PASSES_LANE_RUNNER_H_

#include <algorithm>
#include <cstdint>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/passes/indexed_passes.h"
#include "odocal/refine/passes/lanes.h"

// Four lanes (AVX2) with the vector lanes (lanes.h) on x86-64; the CPU
// is asked at run time (UseFourLanes). The portable lanes run two.
#if defined(__x86_64__) && defined(ODOCAL_VECTOR_LANES)
#define ODOCAL_FOUR_LANES 1
#endif

namespace odocal::internal {

// True when a pass of 'width' runs four lanes (kWidest on a CPU with AVX2).
bool UseFourLanes(LaneWidth width);

// A pass's table of n entries: a buffer of this thread's, kept from one
// pass to the next while it is at most kKeptTableBytes, else *once (freed
// with it). Valid until the next PassTable<T> on this thread (a pass calls
// no other pass: not reentrant). A solve runs a pass every step: a fresh
// 128 KB value table each call made glibc trim its heap and fault the pages
// in again every call (BM_RefineJittered 311 against 293 us), and the
// Jacobian's aligned 8.6 KB one cost 247 against 242 us.
constexpr size_t kKeptTableBytes = size_t(1) << 20;
template <typename T>
T* PassTable(size_t n, std::vector<T>* once) {
  static thread_local std::vector<T> kept;
  std::vector<T>& table = n * sizeof(T) <= kKeptTableBytes ? kept : *once;
  if (table.size() < n) table.resize(n);
  return table.data();
}

// What a step reads of its increment (MidHeadingOf, AdvanceArcState), in
// the order the lanes load it (LoadTransposed, N fields at a time); aligned
// as LoadRow needs.
struct alignas(32) StepFields {
  double chord_m, dtheta_rad, cos_half, sin_half;
};
static_assert(sizeof(StepFields) == 4 * sizeof(double));

inline StepFields StepFieldsOf(const ArcIncrement<double>& inc) {
  return {inc.chord_m, inc.dtheta_rad, inc.cos_half, inc.sin_half};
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

// The state of N logs in lockstep (ArcState of Lanes<N> here; the
// Jacobian's JacobianLane has the same four functions in
// indexed_passes.cc): lane i as a state of its own, reset to the start, and
// its heading resynchronised as the template's AdvanceArcState does every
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
    // is addressed lane by lane above and below; stepping it in place made
    // a four-lane Jacobian pass 22.8 us instead of 16.8).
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

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PASSES_LANE_RUNNER_H_
