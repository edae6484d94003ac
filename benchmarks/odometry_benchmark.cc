// BM_Integrate: one nominal odometry pass over a commanded 4 m UMBmark square
// (0.2 m/s, 0.1 s samples: 864 samples), so that solves can be quoted in
// passes.
#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace {

void BM_Integrate(benchmark::State& state) {
  const odocal::RobotParams robot = odocal::PaperRobot();
  std::vector<odocal::EncoderSample> log;
  CHECK(odocal::CommandedSquareCounts(robot,
                                      static_cast<double>(state.range(0)),
                                      odocal::Direction::kCw,
                                      0.2,
                                      0.1,
                                      &log,
                                      nullptr));
  for (auto _ : state) {
    benchmark::DoNotOptimize(odocal::IntegrateOdometry(robot, log));
  }
  state.SetItemsProcessed(state.iterations() * int64_t(log.size() - 1));
  state.counters["samples"] = double(log.size() - 1);
}
BENCHMARK(BM_Integrate)->Arg(1)->Arg(4)->Arg(16);

}  // namespace

BENCHMARK_MAIN();
