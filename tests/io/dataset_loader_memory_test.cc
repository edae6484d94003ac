// Peak memory of LoadDataset against the length of an encoder log: it must
// grow linearly (docs/performance.md states the bytes per sample). Each load
// runs in a forked child and its peak resident set is read from wait4's
// ru_maxrss, so earlier loads in this process do not mask later ones.
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/dataset.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

// A UMBmark dataset in 'dir' whose CW run logs 'num_samples' samples (the
// CCW run is commanded: about 60 samples for its 1 m square).
void WriteDatasetOfSamples(const std::string& dir, int64_t num_samples) {
  std::filesystem::create_directories(dir);
  testing::WriteText(dir + "/dataset.yaml",
                     "format: odocal/1\n"
                     "robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, "
                     "wheelbase_m: 0.385}\n"
                     "experiment: {type: umbmark, side_m: 1.0}\n"
                     "runs:\n"
                     "  - {id: cw, direction: cw, encoders: cw.csv, "
                     "end: {x_m: 0, y_m: 0}}\n"
                     "  - {id: ccw, direction: ccw, end: {x_m: 0, y_m: 0}}\n");
  std::FILE* out = std::fopen((dir + "/cw.csv").c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs("t_s,left_ticks,right_ticks\n", out);
  // 10 ms samples, about 9 counts each: lines like "12345.67,1111111,999999".
  for (int64_t k = 0; k < num_samples; ++k) {
    std::fprintf(out,
                 "%.2f,%lld,%lld\n",
                 0.01 * static_cast<double>(k),
                 static_cast<long long>(9 * k),
                 static_cast<long long>(8 * k));
  }
  std::fclose(out);
}

// The peak resident set (KiB) of a child process that loads 'dir'.
int64_t PeakKiBOfLoad(const std::string& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    Dataset dataset;
    std::string error;
    ::_exit(LoadDataset(dir, &dataset, &error) ? 0 : 1);
  }
  int status = 0;
  struct rusage usage = {};
  EXPECT_EQ(::wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << dir;
  return usage.ru_maxrss;
}

// Linear growth: the memory above a tiny load's doubles from 0.5 M to 1 M
// samples. The band [1.7, 2.3] leaves room for allocator rounding and the
// page granularity of the resident set, and fails for anything quadratic
// (ratio 4) or a fixed-size buffer (ratio 1).
//
// And the bytes per sample: a loaded sample is one EncoderSample (24 bytes:
// t_s and two int64 counts) and the reader keeps nothing else per sample (it
// streams the file in 1 MiB blocks and reserves the samples from a count of
// the lines). kMaxPeakBytesPerSample = 30 allows 6 bytes (25 %) for page and
// allocator rounding; keeping the file's text (26 bytes per line here) or
// one more double per sample (8) exceeds it, as did the reader before
// (285 bytes per sample, docs/performance.md).
TEST(LoadDatasetMemory, GrowsLinearlyWithTheSamplesOfALog) {
  constexpr double kMaxPeakBytesPerSample = 30.0;
  const std::string root = testing::MakeTempDir("memory");
  WriteDatasetOfSamples(root + "/tiny", 1000);
  WriteDatasetOfSamples(root + "/one", 500000);
  WriteDatasetOfSamples(root + "/two", 1000000);
  const int64_t base_kib = PeakKiBOfLoad(root + "/tiny");
  const int64_t one_kib = PeakKiBOfLoad(root + "/one");
  const int64_t two_kib = PeakKiBOfLoad(root + "/two");
  const double ratio = static_cast<double>(two_kib - base_kib) /
                       static_cast<double>(one_kib - base_kib);
  const double bytes_per_sample =
      1024.0 * static_cast<double>(two_kib - base_kib) / 1e6;
  RecordProperty("peak_bytes_per_sample", std::to_string(bytes_per_sample));
  EXPECT_GT(ratio, 1.7) << base_kib << " " << one_kib << " " << two_kib;
  EXPECT_LT(ratio, 2.3) << base_kib << " " << one_kib << " " << two_kib;
  EXPECT_LE(bytes_per_sample, kMaxPeakBytesPerSample)
      << base_kib << " " << one_kib << " " << two_kib;
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace odocal
