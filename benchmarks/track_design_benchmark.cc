// Costs of the track-design study (docs/performance.md, "Track design"):
//   BM_DesignTrialAllMethods : one (side, trial) pair of the default study
//                              at side L (Table-1 noise, E_b 0.96, E_d 0.98):
//                              simulate 5 + 5 runs, six closed forms, the
//                              refinement (default options), seven
//                              validation squares. Arg: L in metres.
//   BM_DesignTrialClosedForms: the same without the refinement.
//   BM_CramerRaoBound        : the bound of one side (two Jet passes).
#include <string>

#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/track_design.h"

namespace {

odocal::DesignOptions OneTrial(double side_m) {
  odocal::DesignOptions options;
  options.robot = odocal::PaperRobot();
  options.sides_m = {side_m};
  options.trials = 1;
  options.jobs = 1;
  return options;
}

void BM_DesignTrialAllMethods(benchmark::State& state) {
  odocal::DesignOptions options = OneTrial(double(state.range(0)));
  for (auto _ : state) {
    odocal::DesignResult result;
    std::string error;
    CHECK(odocal::DesignTrack(options, &result, &error)) << error;
    benchmark::DoNotOptimize(result.sides[0].methods[0].e_b_rmse);
    ++options.seed;
  }
}
BENCHMARK(BM_DesignTrialAllMethods)
    ->Arg(1)
    ->Arg(4)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DesignTrialClosedForms(benchmark::State& state) {
  odocal::DesignOptions options = OneTrial(double(state.range(0)));
  options.methods = {"umbmark",
                     "umbmark_y",
                     "umbmark_xy",
                     "coupled",
                     "coupled_y",
                     "coupled_xy"};
  for (auto _ : state) {
    odocal::DesignResult result;
    std::string error;
    CHECK(odocal::DesignTrack(options, &result, &error)) << error;
    benchmark::DoNotOptimize(result.sides[0].methods[0].e_b_rmse);
    ++options.seed;
  }
}
BENCHMARK(BM_DesignTrialClosedForms)
    ->Arg(1)
    ->Arg(4)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_CramerRaoBound(benchmark::State& state) {
  const odocal::RobotParams robot = odocal::PaperRobot();
  for (auto _ : state) {
    odocal::CramerRaoBound bound;
    std::string error;
    CHECK(odocal::ComputeCramerRaoBound(robot,
                                        {0.96, 0.98, 1.0},
                                        odocal::DiameterModel::kAvg,
                                        double(state.range(0)),
                                        5,
                                        0.2,
                                        0.1,
                                        0.1,
                                        &bound,
                                        &error))
        << error;
    benchmark::DoNotOptimize(bound.e_b_std);
  }
}
BENCHMARK(BM_CramerRaoBound)
    ->Arg(4)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
