#include "odocal/util/ordered_parallel.h"

#include <atomic>
#include <chrono>
#include <cstddef>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// Items finish in a scrambled order (a pseudo-random sleep each), so an
// in-order hand-over is not an accident of timing.
void SleepScrambled(size_t i) {
  std::this_thread::sleep_for(std::chrono::microseconds((i * 7919) % 300));
}

TEST(RunOrderedTest, ConsumesEveryItemOnceInIndexOrderForAnyJobs) {
  for (int jobs : {0, 1, 2, 3, 8}) {
    std::vector<size_t> consumed;
    RunOrdered<size_t>(
        200,
        jobs,
        /*window=*/4,
        [](size_t i) {
          SleepScrambled(i);
          return i * i;
        },
        [&](size_t i, size_t square) {
          EXPECT_EQ(square, i * i);
          consumed.push_back(i);
        });
    ASSERT_EQ(consumed.size(), 200u) << "jobs " << jobs;
    for (size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], i);
  }
}

TEST(RunOrderedTest, NeverStartsAnItemBeyondTheWindow) {
  const size_t window = 3;
  std::atomic<size_t> consumed{0};
  std::atomic<bool> violated{false};
  RunOrdered<int>(
      300,
      4,
      window,
      [&](size_t i) {
        // Item i may start only when i < consumed + window.
        if (i >= consumed.load() + window) violated = true;
        SleepScrambled(i);
        return 0;
      },
      [&](size_t, int) { consumed.fetch_add(1); });
  EXPECT_FALSE(violated.load());
  EXPECT_EQ(consumed.load(), 300u);
}

TEST(RunOrderedTest, AnExceptionInComputeReachesTheCallerAfterAllWorkersStop) {
  for (int jobs : {1, 2, 4}) {
    size_t consumed = 0;
    EXPECT_THROW(RunOrdered<int>(
                     100,
                     jobs,
                     8,
                     [](size_t i) {
                       if (i == 37) throw std::runtime_error("item 37");
                       return int(i);
                     },
                     [&](size_t, int) { ++consumed; }),
                 std::runtime_error);
    // Everything before the failing item may have been consumed; it and
    // nothing after it is.
    EXPECT_LE(consumed, 37u) << "jobs " << jobs;
  }
}

TEST(RunOrderedTest, ZeroItemsCallNothing) {
  RunOrdered<int>(
      0,
      2,
      1,
      [](size_t) -> int {
        ADD_FAILURE();
        return 0;
      },
      [](size_t, int) { ADD_FAILURE(); });
}

}  // namespace
}  // namespace odocal::internal
