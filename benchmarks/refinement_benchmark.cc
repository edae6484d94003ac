// BM_RefineSquare: the refinement of a 4 m UMBmark square, 5 runs per
// direction, 0.1 s samples (864 per run), Table-1 endpoint noise (29.3 cm per
// axis, std known), from the umbmark_xy closed-form start, default options
// (global start strategy). Variants show what each part costs:
//   BM_RefineSquareGivenStart   : the same, start strategy "given" (one
//                                 solve).
//   BM_RefineSquareDistinctLogs : every run's count increments jittered by
//                                 +-1 per sample (a random walk of the
//                                 readings), so no two logs are equal and no
//                                 samples merge.
//   BM_RefineJittered           : issue 18's case: the square with every
//                                 reading after the first jittered by an
//                                 independent -1, 0 or +1 count per wheel and
//                                 sample (SplitMix64, reproduced bit for bit
//                                 by benchmarks/python/refine_square.py
//                                 --jitter_seed); global:0 is the given start.
//   BM_RefineSquare16m          : issue 8's 16 m case (E_b 0.96, E_d 0.98,
//                                 one noise-free run per direction).
//   BM_RelativeMotions4000      : issue 27: a relative-motions session of
//                                 4000 intervals (RelativeMotions4000Session
//                                 below) calibrated end to end: closed form,
//                                 trimming, Ceres fit, verdicts, covariance.
//   BM_PassOverOneRun, BM_JacobianPassAllRuns, BM_ScreenCompression:
//                                 single passes (below).
// Counters: passes = integrations of every log with the analytic Jacobian
// per refinement (one per point Ceres evaluated), grid_points = the global
// start's value-only passes. BM_Integrate (odometry_benchmark) times one
// nominal pass over one run. docs/performance.md has the numbers.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/core/count_increments.h"
#include "odocal/methods.h"
#include "odocal/refine/passes/screen.h"
#include "odocal/refine/segment_predictions.h"
#include "odocal/refinement.h"
#include "odocal/simulation.h"

namespace {

odocal::Dataset Square(double side_m,
                       odocal::ErrorParams truth,
                       int runs,
                       double endpoint_std_m,
                       uint64_t seed) {
  odocal::SimulationOptions options;
  options.nominal = odocal::PaperRobot();
  options.side_m = side_m;
  options.errors = truth;
  options.runs_per_direction = runs;
  options.endpoint_std_m = endpoint_std_m;
  options.seed = seed;
  options.nominal = odocal::PaperRobot();
  odocal::Dataset dataset;
  std::string error;
  CHECK(odocal::SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

void JitterCounts(odocal::Dataset* dataset, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> jitter(-1, 1);
  for (auto& run : dataset->runs) {
    int64_t offset_left = 0, offset_right = 0;
    for (size_t i = 1; i + 1 < run.encoders.size(); ++i) {
      offset_left += jitter(rng);
      offset_right += jitter(rng);
      run.encoders[i].left_ticks += offset_left;
      run.encoders[i].right_ticks += offset_right;
    }
  }
}

// SplitMix64 (Steele, Lea and Flood 2014): a stream that numpy reproduces.
uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Adds -1, 0 or +1 (the stream value mod 3, minus 1) to every reading after
// the first, left then right, sample by sample, run by run.
void JitterReadings(odocal::Dataset* dataset, uint64_t seed) {
  uint64_t state = seed;
  for (auto& run : dataset->runs) {
    for (size_t i = 1; i < run.encoders.size(); ++i) {
      run.encoders[i].left_ticks += int64_t(SplitMix64(&state) % 3) - 1;
      run.encoders[i].right_ticks += int64_t(SplitMix64(&state) % 3) - 1;
    }
  }
}

void RunRefinement(benchmark::State& state,
                   const odocal::Dataset& dataset,
                   const odocal::RefinementOptions& options) {
  odocal::ErrorParams start;
  std::string error;
  CHECK(odocal::DefaultRefinementStart(dataset, &start, &error)) << error;
  odocal::RefinementResult result;
  for (auto _ : state) {
    CHECK(odocal::RefineCalibration(dataset, options, start, &result, &error))
        << error;
    benchmark::DoNotOptimize(&result);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["starts"] = result.num_starts;
  state.counters["grid_points"] = result.grid_points;
  state.counters["passes"] = result.num_passes;
  state.counters["E_b"] = result.e_b;
  state.counters["E_d"] = result.e_d;
}

const odocal::ErrorParams kPaperErrors{0.99, 1.01, 1.0};

void BM_RefineSquare(benchmark::State& state) {
  RunRefinement(state,
                Square(4.0, kPaperErrors, 5, 0.293, 1),
                odocal::RefinementOptions());
}
BENCHMARK(BM_RefineSquare)->Unit(benchmark::kMicrosecond);

void BM_RefineSquareGivenStart(benchmark::State& state) {
  odocal::RefinementOptions options;
  options.start_strategy = odocal::StartStrategy::kGiven;
  RunRefinement(state, Square(4.0, kPaperErrors, 5, 0.293, 1), options);
}
BENCHMARK(BM_RefineSquareGivenStart)->Unit(benchmark::kMicrosecond);

void BM_RefineSquareDistinctLogs(benchmark::State& state) {
  odocal::Dataset dataset = Square(4.0, kPaperErrors, 5, 0.293, 1);
  JitterCounts(&dataset, 5);
  odocal::RefinementOptions options;
  options.start_strategy = state.range(0) == 0 ? odocal::StartStrategy::kGiven
                                               : odocal::StartStrategy::kGlobal;
  RunRefinement(state, dataset, options);
}
BENCHMARK(BM_RefineSquareDistinctLogs)
    ->ArgName("global")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

// The seed of the jitter stream (scripts/bench passes it to the twin).
constexpr uint64_t kJitterSeed = 18;

void BM_RefineJittered(benchmark::State& state) {
  odocal::Dataset dataset = Square(4.0, kPaperErrors, 5, 0.293, 1);
  JitterReadings(&dataset, kJitterSeed);
  odocal::RefinementOptions options;
  options.start_strategy = state.range(0) == 0 ? odocal::StartStrategy::kGiven
                                               : odocal::StartStrategy::kGlobal;
  RunRefinement(state, dataset, options);
}
BENCHMARK(BM_RefineJittered)
    ->ArgName("global")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

// One pass over one jittered 864-sample run (items = samples): kind 0 the
// plain double pass of the template, 1 the analytic Jacobian as the solves
// run it (IntegrateWithJacobian on the log indexed once: one sin/cos per
// distinct increment), 2 the same Jacobian by autodiff (Jet<3>, the pass
// the solves used before issue 18).
void BM_PassOverOneRun(benchmark::State& state) {
  using odocal::internal::CountIncrement;
  odocal::Dataset dataset = Square(4.0, kPaperErrors, 5, 0.293, 1);
  JitterReadings(&dataset, kJitterSeed);
  const std::vector<CountIncrement> log =
      odocal::internal::IncrementsFromLog(dataset.runs.front().encoders);
  const odocal::internal::IndexedLogs indexed = odocal::internal::IndexLogs(
      {std::make_shared<const std::vector<CountIncrement>>(log)});
  std::vector<
      odocal::internal::Pose2T<odocal::internal::SegmentPrediction::Jet>>
      poses;
  const odocal::RobotParams nominal = dataset.robot;
  const double errors[odocal::kNumErrorParams] = {0.99, 1.01, 1.0};
  using Jet = odocal::internal::SegmentPrediction::Jet;
  const auto jet_scales = odocal::internal::WheelScalesFromErrors(
      nominal, Jet(0.99, 0), Jet(1.01, 1), Jet(1.0, 2));
  const auto scales =
      odocal::internal::WheelScalesFromErrors(nominal, 0.99, 1.01, 1.0);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      benchmark::DoNotOptimize(
          odocal::internal::IntegrateIncrements(log, scales));
    } else if (state.range(0) == 1) {
      odocal::internal::IntegrateWithJacobian(indexed, nominal, errors, &poses);
      benchmark::DoNotOptimize(poses.data());
    } else {
      benchmark::DoNotOptimize(
          odocal::internal::IntegrateIncrements(log, jet_scales));
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(log.size()));
}
BENCHMARK(BM_PassOverOneRun)->ArgName("kind")->Arg(0)->Arg(1)->Arg(2);

// One Jacobian pass over all ten jittered runs of BM_RefineJittered, as a
// solve's evaluation makes it (items = samples): lanes:2 two logs per SSE2
// register, lanes:4 four per AVX2 register (where the CPU has AVX2; else
// two again).
void BM_JacobianPassAllRuns(benchmark::State& state) {
  using odocal::internal::CountIncrement;
  odocal::Dataset dataset = Square(4.0, kPaperErrors, 5, 0.293, 1);
  JitterReadings(&dataset, kJitterSeed);
  std::vector<odocal::internal::IncrementsPtr> logs;
  for (const odocal::DatasetRun& run : dataset.runs) {
    logs.push_back(std::make_shared<const std::vector<CountIncrement>>(
        odocal::internal::IncrementsFromLog(run.encoders)));
  }
  const odocal::internal::IndexedLogs indexed =
      odocal::internal::IndexLogs(logs);
  const odocal::internal::LaneWidth width =
      state.range(0) == 4 ? odocal::internal::LaneWidth::kWidest
                          : odocal::internal::LaneWidth::kTwo;
  std::vector<
      odocal::internal::Pose2T<odocal::internal::SegmentPrediction::Jet>>
      poses;
  const double errors[odocal::kNumErrorParams] = {0.99, 1.01, 1.0};
  for (auto _ : state) {
    odocal::internal::IntegrateWithJacobian(
        indexed, dataset.robot, errors, &poses, width);
    benchmark::DoNotOptimize(poses.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) *
                          int64_t(indexed.of_sample.size()));
  const bool four = width == odocal::internal::LaneWidth::kWidest &&
                    odocal::internal::WidestLaneWidth() ==
                        odocal::internal::LaneWidth::kWidest;
  state.SetLabel(four ? "4 lanes (AVX2)" : "2 lanes (SSE2)");
}
BENCHMARK(BM_JacobianPassAllRuns)->ArgName("lanes")->Arg(2)->Arg(4);

// The grid screen's compression of all ten jittered runs of
// BM_RefineJittered (items = samples), at the 1 mm per merged arc that
// SegmentPredictions asks for.
void BM_ScreenCompression(benchmark::State& state) {
  using odocal::internal::CountIncrement;
  odocal::Dataset dataset = Square(4.0, kPaperErrors, 5, 0.293, 1);
  JitterReadings(&dataset, kJitterSeed);
  std::vector<std::vector<CountIncrement>> logs;
  int64_t samples = 0;
  for (const odocal::DatasetRun& run : dataset.runs) {
    logs.push_back(odocal::internal::IncrementsFromLog(run.encoders));
    samples += int64_t(logs.back().size());
  }
  const double unit[odocal::kNumErrorParams] = {1.0, 1.0, 1.0};
  const double max_factor =
      1e-3 / odocal::internal::ScreenBoundScale(dataset.robot, unit);
  size_t arcs = 0;
  for (auto _ : state) {
    arcs = 0;
    for (const std::vector<CountIncrement>& log : logs) {
      const odocal::internal::ScreenLog screen =
          odocal::internal::CompressForScreen(log, max_factor);
      arcs += screen.arcs.size();
      benchmark::DoNotOptimize(screen.bound_counts2);
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * samples);
  state.counters["arcs"] = double(arcs);
}
BENCHMARK(BM_ScreenCompression);

void BM_RefineSquare16m(benchmark::State& state) {
  RunRefinement(state,
                Square(16.0, {0.96, 0.98, 1.0}, 1, 0.0, 1),
                odocal::RefinementOptions());
}
BENCHMARK(BM_RefineSquare16m)->Unit(benchmark::kMicrosecond);

// The data of BM_RelativeMotions4000 (what a twin must regenerate): the
// paper's robot (D = 0.150 m, b = 0.385 m), E = (1.03, 0.985, 1.02), a
// lidar at (-0.12 m, 0.07 m, -107 deg), one run of 4000 mixed arcs of
// 0.8 s (speed uniform in +-0.3 m/s, yaw rate in +-0.8 rad/s), noise
// 0.002 m per position axis and 0.003 rad in yaw, 5 % gross outliers, no
// slip, seed 1 (SimulateRelativeMotions; `odocal simulate` writes the same
// session from the same options).
odocal::Dataset RelativeMotions4000Session() {
  odocal::MotionSimulationOptions options;
  options.nominal = odocal::PaperRobot();
  options.errors = {1.03, 0.985, 1.02};
  options.sensor_mount = {-0.12, 0.07, -107.0 * M_PI / 180.0};
  options.intervals_per_run = 4000;
  options.interval_s = 0.8;
  options.max_speed_mps = 0.3;
  options.max_yaw_rate_rad_s = 0.8;
  options.motion_position_std_m = 0.002;
  options.motion_yaw_std_rad = 0.003;
  options.outlier_fraction = 0.05;
  options.seed = 1;
  odocal::Dataset dataset;
  std::string error;
  CHECK(odocal::SimulateRelativeMotions(options, &dataset, &error)) << error;
  return dataset;
}

void BM_RelativeMotions4000(benchmark::State& state) {
  const odocal::Dataset dataset = RelativeMotions4000Session();
  odocal::RefinementResult result;
  for (auto _ : state) {
    std::string error;
    CHECK(odocal::RefineCalibration(dataset,
                                    odocal::RefinementOptions(),
                                    odocal::ErrorParams(),
                                    &result,
                                    &error))
        << error;
    // Not DoNotOptimize(result.e_b): its "+r" constraint on a double
    // returns garbage with GCC 12 (benchmark 1.7).
    benchmark::ClobberMemory();
  }
  CHECK(result.usable) << result.reason;
  state.counters["E_b"] = result.e_b;
  state.counters["E_s"] = result.e_s;
  state.counters["yaw_rad"] = result.sensor_mount.yaw_rad;
  state.counters["outliers"] = result.num_outliers;
}
BENCHMARK(BM_RelativeMotions4000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
