// Encoder readings as real encoders give them: every reading after the first
// of every run moved by an independent -1, 0 or +1 count per wheel, so that
// no two samples of a log merge and no two logs are equal.
#ifndef ODOCAL_TESTS_TEST_UTIL_JITTER_H_
#define ODOCAL_TESTS_TEST_UTIL_JITTER_H_

#include <cstdint>
#include <random>

#include "odocal/dataset.h"

namespace odocal::testing {

inline void JitterReadings(uint64_t seed, Dataset* dataset) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_int_distribution<int> jitter(-1, 1);
  for (DatasetRun& run : dataset->runs) {
    for (size_t i = 1; i < run.encoders.size(); ++i) {
      run.encoders[i].left_ticks += jitter(rng);
      run.encoders[i].right_ticks += jitter(rng);
    }
  }
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_JITTER_H_
