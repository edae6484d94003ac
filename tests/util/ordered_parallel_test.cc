#include "odocal/util/ordered_parallel.h"

#include <atomic>
#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <random>
#include <set>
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

TEST(RunOrderedTest, AnExceptionInConsumeStopsTheRunAndReachesTheCaller) {
  for (int jobs : {1, 2, 4}) {
    std::vector<size_t> consumed;
    EXPECT_THROW(RunOrdered<size_t>(
                     100,
                     jobs,
                     4,
                     [](size_t i) {
                       SleepScrambled(i);
                       return i;
                     },
                     [&](size_t i, size_t value) {
                       EXPECT_EQ(value, i);
                       consumed.push_back(i);
                       if (i == 20) throw std::runtime_error("consumer");
                     }),
                 std::runtime_error);
    // Items 0..20 reached consume in order (20 threw); nothing after.
    ASSERT_EQ(consumed.size(), 21u) << "jobs " << jobs;
    for (size_t i = 0; i < consumed.size(); ++i) EXPECT_EQ(consumed[i], i);
  }
}

TEST(RunOrderedTest, AnExceptionInTheFirstItemConsumesNothing) {
  for (int jobs : {2, 3}) {
    size_t consumed = 0;
    EXPECT_THROW(RunOrdered<int>(
                     50,
                     jobs,
                     4,
                     [](size_t i) -> int {
                       if (i == 0) throw std::runtime_error("item 0");
                       SleepScrambled(i);
                       return 1;
                     },
                     [&](size_t, int) { ++consumed; }),
                 std::runtime_error);
    EXPECT_EQ(consumed, 0u) << "jobs " << jobs;
  }
}

TEST(RunOrderedTest, AWindowOfOneComputesOneItemAtATimeInOrder) {
  // With window 1, item i may start only once item i - 1 is consumed: the
  // computations never overlap and run in index order.
  std::atomic<int> running{0};
  std::atomic<bool> overlapped{false};
  std::vector<size_t> started;
  std::mutex started_mutex;
  std::vector<size_t> consumed;
  RunOrdered<size_t>(
      60,
      3,
      /*window=*/1,
      [&](size_t i) {
        if (running.fetch_add(1) != 0) overlapped = true;
        {
          std::lock_guard<std::mutex> lock(started_mutex);
          started.push_back(i);
        }
        SleepScrambled(i);
        running.fetch_sub(1);
        return i;
      },
      [&](size_t i, size_t value) {
        EXPECT_EQ(value, i);
        consumed.push_back(i);
      });
  EXPECT_FALSE(overlapped.load());
  ASSERT_EQ(started.size(), 60u);
  ASSERT_EQ(consumed.size(), 60u);
  for (size_t i = 0; i < 60; ++i) {
    EXPECT_EQ(started[i], i);
    EXPECT_EQ(consumed[i], i);
  }
}

TEST(RunOrderedTest, UsesAtMostJobsThreadsTheCallerIncludedAndConsumesOnIt) {
  // jobs threads in all: the calling thread computes as well (no third,
  // consuming-only thread), and every consume runs on it. Also more jobs
  // than items, and a single item.
  const std::thread::id caller = std::this_thread::get_id();
  for (const auto& [count, jobs] : std::vector<std::pair<size_t, int>>{
           {200, 2}, {200, 3}, {3, 8}, {1, 4}}) {
    std::mutex mutex;
    std::set<std::thread::id> computing;
    size_t consumed = 0;
    RunOrdered<size_t>(
        count,
        jobs,
        4,
        [&](size_t i) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            computing.insert(std::this_thread::get_id());
          }
          SleepScrambled(i);
          return i;
        },
        [&](size_t i, size_t value) {
          EXPECT_EQ(std::this_thread::get_id(), caller);
          EXPECT_EQ(value, i);
          EXPECT_EQ(i, consumed);
          ++consumed;
        });
    computing.insert(caller);
    EXPECT_EQ(consumed, count) << "jobs " << jobs;
    EXPECT_LE(computing.size(), std::min<size_t>(size_t(jobs), count))
        << "count " << count << ", jobs " << jobs;
  }
}

// Counts of TrackedResult payloads destroyed, and of those destroyed on
// another thread than the one that computed them.
struct DestroyTally {
  std::mutex mutex;
  size_t destroyed = 0;
  size_t elsewhere = 0;
};
DestroyTally tally;

// A result that records, when it is destroyed with its payload, whether
// that happens on the thread that computed it.
struct TrackedResult {
  TrackedResult() = default;
  explicit TrackedResult(std::vector<int> payload_in)
      : payload(std::move(payload_in)), made_on(std::this_thread::get_id()) {}
  TrackedResult(TrackedResult&&) = default;
  TrackedResult& operator=(TrackedResult&& other) {
    Release();
    payload = std::move(other.payload);
    made_on = other.made_on;
    return *this;
  }
  ~TrackedResult() { Release(); }
  void Release() {
    if (payload.empty()) return;
    std::lock_guard<std::mutex> lock(tally.mutex);
    ++tally.destroyed;
    if (made_on != std::this_thread::get_id()) ++tally.elsewhere;
    payload.clear();
  }
  std::vector<int> payload;
  std::thread::id made_on;
};

TEST(RunOrderedTest, AResultTakenByReferenceIsDestroyedWhereItWasComputed) {
  for (int jobs : {1, 2, 3}) {
    tally.destroyed = tally.elsewhere = 0;
    size_t sum = 0;
    RunOrdered<TrackedResult>(
        150,
        jobs,
        4,
        [](size_t i) {
          SleepScrambled(i);
          return TrackedResult(std::vector<int>(8, int(i)));
        },
        [&](size_t i, const TrackedResult& result) {
          ASSERT_EQ(result.payload.size(), 8u);
          EXPECT_EQ(result.payload[0], int(i));
          sum += size_t(result.payload[0]);
        });
    EXPECT_EQ(sum, 149u * 150u / 2) << "jobs " << jobs;
    EXPECT_EQ(tally.destroyed, 150u) << "jobs " << jobs;
    EXPECT_EQ(tally.elsewhere, 0u) << "jobs " << jobs;
  }
}

}  // namespace
}  // namespace odocal::internal
