// The one worker pool of odocal: computes items on several threads and hands
// the results to the calling thread in index order, with a bounded window so
// that memory does not grow with the number of items. Used by the batch
// engine (CalibrateMany) and by the track-design Monte Carlo.
#ifndef ODOCAL_UTIL_ORDERED_PARALLEL_H_
#define ODOCAL_UTIL_ORDERED_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace odocal::internal {

// Calls compute(i) for every i in [0, count) on min(jobs, count) threads (the
// calling thread only waits and consumes) and consume(i, std::move(result))
// on the calling thread for i = 0, 1, 2, ... in order. A worker starts item i
// only when i < next_to_consume + window, so at most 'window' finished
// results wait for an earlier, slower one. compute must be safe to call from
// several threads at once and should not throw: an exception that escapes it
// is rethrown on the calling thread after every worker has stopped. jobs and
// window are clamped to at least 1; jobs <= 1 runs everything on the calling
// thread. Result must be default-constructible and movable.
template <typename Result, typename Compute, typename Consume>
void RunOrdered(size_t count,
                int jobs,
                size_t window,
                const Compute& compute,
                const Consume& consume) {
  window = std::max<size_t>(window, 1);
  if (jobs <= 1 || count <= 1) {
    for (size_t i = 0; i < count; ++i) consume(i, compute(i));
    return;
  }
  const size_t num_workers = std::min<size_t>(size_t(jobs), count);

  std::mutex mutex;
  std::condition_variable result_ready;  // Workers -> consumer.
  std::condition_variable window_moved;  // Consumer -> workers.
  std::map<size_t, Result> finished;     // Waiting to be consumed.
  size_t next_to_start = 0;
  size_t next_to_consume = 0;
  bool stop = false;
  std::exception_ptr failure;

  const auto work = [&]() {
    for (;;) {
      size_t index;
      {
        std::unique_lock<std::mutex> lock(mutex);
        window_moved.wait(lock, [&] {
          return stop || next_to_start >= count ||
                 next_to_start < next_to_consume + window;
        });
        if (stop || next_to_start >= count) return;
        index = next_to_start++;
      }
      try {
        Result result = compute(index);
        std::lock_guard<std::mutex> lock(mutex);
        finished.emplace(index, std::move(result));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        window_moved.notify_all();
      }
      result_ready.notify_one();
    }
  };

  std::vector<std::thread> workers;
  workers.reserve(num_workers);
  for (size_t j = 0; j < num_workers; ++j) workers.emplace_back(work);

  for (;;) {
    Result result;
    {
      std::unique_lock<std::mutex> lock(mutex);
      result_ready.wait(
          lock, [&] { return stop || finished.count(next_to_consume) > 0; });
      if (stop) break;
      auto it = finished.find(next_to_consume);
      result = std::move(it->second);
      finished.erase(it);
    }
    // Consume outside the lock; a throwing consumer stops the workers too.
    try {
      consume(next_to_consume, std::move(result));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++next_to_consume;
      if (next_to_consume == count) stop = true;
    }
    window_moved.notify_all();
    if (next_to_consume == count || failure) break;
  }
  for (std::thread& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_ORDERED_PARALLEL_H_
