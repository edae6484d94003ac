// BM_RefineSquare: the refinement of a 4 m UMBmark square, 5 runs per
// direction, 0.1 s samples (864 per run), Table-1 endpoint noise (29.3 cm per
// axis, std known), from the umbmark_xy closed-form start, default options
// (global start strategy). Variants show what each part costs:
//   BM_RefineSquareGivenStart    : the same, start strategy "given" (one
//   solve). BM_RefineSquareDistinctLogs  : every run's counts jittered by +-1
//   count per
//                                  sample (as real encoders), so no two logs
//                                  are equal and no samples merge: the
//                                  per-sample integration cost.
//   BM_RefineSquare16m           : issue 8's 16 m case (E_b 0.96, E_d 0.98,
//                                  one noise-free run per direction).
// BM_Integrate (odometry_benchmark) times one nominal pass over one run, so
// the solve can be quoted in passes. docs/performance.md has the numbers.
#include <random>
#include <string>

#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/methods.h"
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

void BM_RefineSquare16m(benchmark::State& state) {
  RunRefinement(state,
                Square(16.0, {0.96, 0.98, 1.0}, 1, 0.0, 1),
                odocal::RefinementOptions());
}
BENCHMARK(BM_RefineSquare16m)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
