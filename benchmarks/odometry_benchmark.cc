// One nominal odometry pass (IntegrateOdometry) over a UMBmark square at
// 0.2 m/s with 0.1 s samples (864 samples for 4 m), so that solves can be
// quoted in passes:
//   BM_Integrate/L           the commanded square of side L m: runs of
//                            samples with proportional counts are one arc
//                            (count_increments.h), eight steps per square;
//   BM_IntegrateJittered/L   the same counts with +-1 count of jitter on
//                            each wheel per sample (a real log): every
//                            sample is a step of its own, one sin/cos each.
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace {

std::vector<odocal::EncoderSample> SquareCounts(double side_m) {
  std::vector<odocal::EncoderSample> log;
  CHECK(odocal::CommandedSquareCounts(odocal::PaperRobot(),
                                      side_m,
                                      odocal::Direction::kCw,
                                      0.2,
                                      0.1,
                                      &log,
                                      nullptr));
  return log;
}

void IntegrateLog(const std::vector<odocal::EncoderSample>& log,
                  benchmark::State& state) {
  const odocal::RobotParams robot = odocal::PaperRobot();
  for (auto _ : state) {
    benchmark::DoNotOptimize(odocal::IntegrateOdometry(robot, log));
  }
  state.SetItemsProcessed(state.iterations() * int64_t(log.size() - 1));
  state.counters["samples"] = double(log.size() - 1);
}

void BM_Integrate(benchmark::State& state) {
  IntegrateLog(SquareCounts(static_cast<double>(state.range(0))), state);
}
BENCHMARK(BM_Integrate)->Arg(1)->Arg(4)->Arg(16);

void BM_IntegrateJittered(benchmark::State& state) {
  std::vector<odocal::EncoderSample> log =
      SquareCounts(static_cast<double>(state.range(0)));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(-1, 1);
  for (size_t i = 1; i + 1 < log.size(); ++i) {
    log[i].left_ticks += jitter(rng);
    log[i].right_ticks += jitter(rng);
  }
  IntegrateLog(log, state);
}
BENCHMARK(BM_IntegrateJittered)->Arg(1)->Arg(4)->Arg(16);

}  // namespace

BENCHMARK_MAIN();
