// Loading a dataset whose CW run logs N encoder samples (lines like
// "12345.67,111105,98760", 10 ms apart, 9 and 8 counts per sample; the CCW
// run is commanded): LoadDataset's speed in bytes of CSV per second, and its
// peak memory per sample (docs/performance.md, "Loading datasets").
//
//   BM_LoadDataset/N        wall time of LoadDataset; bytes_per_second is
//                           the CSV's size over that time.
//   BM_LoadDatasetPeak/N    one load in a forked child: the peak resident set
//                           above that of a 1 000-sample load, per sample
//                           (counter "peak_bytes_per_sample").
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "benchmark/benchmark.h"
#include "glog/logging.h"
#include "odocal/dataset.h"

namespace {

namespace fs = std::filesystem;

// The dataset directory of an N-sample log, written once per N.
std::string DatasetOfSamples(int64_t num_samples) {
  const fs::path dir = fs::temp_directory_path() /
                       ("odocal-loading-" + std::to_string(::getpid()) + "-" +
                        std::to_string(num_samples));
  if (fs::exists(dir / "cw.csv")) return dir.string();
  fs::create_directories(dir);
  std::FILE* yaml = std::fopen((dir / "dataset.yaml").c_str(), "w");
  CHECK(yaml != nullptr);
  std::fputs(
      "format: odocal/1\n"
      "robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, "
      "wheelbase_m: 0.385}\n"
      "experiment: {type: umbmark, side_m: 1.0}\n"
      "runs:\n"
      "  - {id: cw, direction: cw, encoders: cw.csv, end: {x_m: 0, y_m: 0}}\n"
      "  - {id: ccw, direction: ccw, end: {x_m: 0, y_m: 0}}\n",
      yaml);
  std::fclose(yaml);
  std::FILE* csv = std::fopen((dir / "cw.csv").c_str(), "w");
  CHECK(csv != nullptr);
  std::fputs("t_s,left_ticks,right_ticks\n", csv);
  for (int64_t k = 0; k < num_samples; ++k) {
    std::fprintf(csv,
                 "%lld.%02lld,%lld,%lld\n",
                 static_cast<long long>(k / 100),
                 static_cast<long long>(k % 100),
                 static_cast<long long>(9 * k),
                 static_cast<long long>(8 * k));
  }
  std::fclose(csv);
  return dir.string();
}

void BM_LoadDataset(benchmark::State& state) {
  const std::string dir = DatasetOfSamples(state.range(0));
  const auto csv_bytes = static_cast<int64_t>(fs::file_size(dir + "/cw.csv"));
  for (auto _ : state) {
    odocal::Dataset dataset;
    std::string error;
    CHECK(odocal::LoadDataset(dir, &dataset, &error)) << error;
    benchmark::DoNotOptimize(dataset.runs.data());
  }
  state.SetBytesProcessed(state.iterations() * csv_bytes);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  fs::remove_all(dir);
}
BENCHMARK(BM_LoadDataset)
    ->Arg(1000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

// The peak resident set (KiB) of a child process that loads 'dir'. The
// heap that earlier benchmarks freed is returned first: a child would start
// with it resident and load into it without growing.
int64_t PeakKiBOfLoad(const std::string& dir) {
  ::malloc_trim(0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    odocal::Dataset dataset;
    std::string error;
    ::_exit(odocal::LoadDataset(dir, &dataset, &error) ? 0 : 1);
  }
  int status = 0;
  struct rusage usage = {};
  CHECK_EQ(::wait4(pid, &status, 0, &usage), pid);
  CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0) << dir;
  return usage.ru_maxrss;
}

void BM_LoadDatasetPeak(benchmark::State& state) {
  const std::string tiny = DatasetOfSamples(1000);
  const std::string dir = DatasetOfSamples(state.range(0));
  int64_t above_kib = 0;
  for (auto _ : state) {
    above_kib = PeakKiBOfLoad(dir) - PeakKiBOfLoad(tiny);
  }
  state.counters["peak_bytes_per_sample"] = 1024.0 *
                                            static_cast<double>(above_kib) /
                                            static_cast<double>(state.range(0));
  fs::remove_all(dir);
  fs::remove_all(tiny);
}
BENCHMARK(BM_LoadDatasetPeak)
    ->Arg(1000000)
    ->Arg(10000000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
