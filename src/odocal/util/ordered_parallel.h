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
class OrderedRun {
 public:
  OrderedRun(size_t count,
             size_t window,
             const Compute& compute,
             const Consume& consume)
      : count_(count), window_(window), compute_(compute), consume_(consume) {}

  void Run(size_t num_workers) {
    std::vector<std::thread> workers;
    workers.reserve(num_workers);
    for (size_t j = 0; j < num_workers; ++j) {
      workers.emplace_back([this] { Work(); });
    }
    ConsumeInOrder();
    for (std::thread& worker : workers) worker.join();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  // A worker: takes the next index inside the window, computes it, files the
  // result; stops when all are taken or on a failure.
  void Work() {
    for (;;) {
      size_t index;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        window_moved_.wait(lock, [&] {
          return stop_ || next_to_start_ >= count_ ||
                 next_to_start_ < next_to_consume_ + window_;
        });
        if (stop_ || next_to_start_ >= count_) return;
        index = next_to_start_++;
      }
      try {
        Result result = compute_(index);
        std::lock_guard<std::mutex> lock(mutex_);
        finished_.emplace(index, std::move(result));
      } catch (...) {
        Stop(std::current_exception());
      }
      result_ready_.notify_one();
    }
  }

  // The calling thread: hands the results over in index order.
  void ConsumeInOrder() {
    while (next_to_consume_ < count_) {
      Result result;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        result_ready_.wait(lock, [&] {
          return stop_ || finished_.count(next_to_consume_) > 0;
        });
        if (stop_) return;
        auto it = finished_.find(next_to_consume_);
        result = std::move(it->second);
        finished_.erase(it);
      }
      try {  // Outside the lock; a throwing consumer stops the workers too.
        consume_(next_to_consume_, std::move(result));
      } catch (...) {
        Stop(std::current_exception());
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++next_to_consume_;
        if (next_to_consume_ == count_) stop_ = true;
      }
      window_moved_.notify_all();
    }
  }

  void Stop(std::exception_ptr failure) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = failure;
      stop_ = true;
    }
    window_moved_.notify_all();
    result_ready_.notify_all();
  }

  const size_t count_;
  const size_t window_;
  const Compute& compute_;
  const Consume& consume_;
  std::mutex mutex_;
  std::condition_variable result_ready_;  // Workers -> consumer.
  std::condition_variable window_moved_;  // Consumer -> workers.
  std::map<size_t, Result> finished_;     // Waiting to be consumed.
  size_t next_to_start_ = 0;
  size_t next_to_consume_ = 0;  // Written by the consumer under the lock.
  bool stop_ = false;
  std::exception_ptr failure_;
};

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
  OrderedRun<Result, Compute, Consume> run(count, window, compute, consume);
  run.Run(std::min<size_t>(size_t(jobs), count));
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_ORDERED_PARALLEL_H_
