// Count-increment logs for the refinement's pass tests: random logs of every
// kind of sample, and a jittered constant-speed log whose increments repeat.
#ifndef ODOCAL_TESTS_TEST_UTIL_INCREMENT_LOGS_H_
#define ODOCAL_TESTS_TEST_UTIL_INCREMENT_LOGS_H_

#include <cmath>
#include <random>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"

namespace odocal::testing {

using internal::CountIncrement;

// Random logs of every kind of sample: straights, arcs, turns in place,
// reversals, samples below the sinc Taylor threshold, standstills.
inline std::vector<CountIncrement> RandomLog(int num_samples,
                                             std::mt19937* rng) {
  std::uniform_real_distribution<double> counts(-3000.0, 3000.0);
  std::uniform_int_distribution<int> kind(0, 4);
  std::uniform_int_distribution<int> jitter(-1, 1);
  std::vector<CountIncrement> log;
  for (int i = 0; i < num_samples; ++i) {
    const double c = std::round(counts(*rng));
    switch (kind(*rng)) {
      case 0:  // Straight with +-1 count of jitter per wheel.
        log.push_back({c + jitter(*rng), c + jitter(*rng)});
        break;
      case 1:  // Turn in place.
        log.push_back({-c, c});
        break;
      case 2:  // Half-turn 1e-6 rad: sinc's Taylor branch.
        log.push_back({c, c + 1.0});
        break;
      case 3:  // Standstill.
        log.push_back({0.0, 0.0});
        break;
      default:  // Any arc.
        log.push_back({c, std::round(counts(*rng))});
    }
  }
  return log;
}

// A log of a constant speed with +-1 count of reading jitter: increments
// of 420..428 counts, so at most 9 x 9 distinct ones among 3000 samples,
// and a turn in place; the solves' indexed passes read each one's step
// quantities from a table.
inline std::vector<CountIncrement> JitteredLog(std::mt19937* rng) {
  std::uniform_int_distribution<int> jitter(-4, 4);
  std::vector<CountIncrement> log;
  for (int i = 0; i < 3000; ++i) {
    const double c = i < 2500 ? 424.0 : 300.0;
    log.push_back({(i < 2500 ? c : -c) + jitter(*rng), c + jitter(*rng)});
  }
  return log;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_INCREMENT_LOGS_H_
