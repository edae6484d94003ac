// The one worker pool of odocal: computes items on several threads and hands
// the results to the calling thread in index order, with a bounded window so
// that memory does not grow with the number of items. Used by the batch
// engine (CalibrateMany) and by the track-design Monte Carlo.
#ifndef ODOCAL_UTIL_ORDERED_PARALLEL_H_
#define ODOCAL_UTIL_ORDERED_PARALLEL_H_

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace odocal::internal {

// Calls compute(i) for every i in [0, count) on min(jobs, count) threads,
// the calling thread one of them, and consume(i, std::move(result)) on the
// calling thread for i = 0, 1, 2, ... in order. A thread starts item i only
// when i < next_to_consume + window, so at most 'window' finished results
// wait for an earlier, slower one. compute must be safe to call from
// several threads at once and should not throw: an exception that escapes
// it (or consume) is rethrown on the calling thread after every other
// thread has stopped, and no later item is consumed. jobs and window are
// clamped to at least 1; jobs <= 1 runs everything on the calling thread.
// Result must be default-constructible and move-assignable.
//
// A consume that takes the result by reference (const Result& or Result&&)
// leaves it to be destroyed on the thread that computed it, when that
// thread reuses its storage: the allocator then frees memory where it was
// allocated instead of taking another thread's arena lock. At most
// min(jobs, count) x window such spent results are kept.
template <typename Result, typename Compute, typename Consume>
class OrderedRun {
 public:
  OrderedRun(size_t count,
             size_t window,
             size_t num_threads,
             const Compute& compute,
             const Consume& consume)
      : count_(count),
        window_(window),
        compute_(compute),
        consume_(consume),
        ring_(window, nullptr),
        entries_(num_threads * window),
        free_(num_threads) {
    for (size_t t = 0; t < num_threads; ++t) {
      free_[t].reserve(window);
      for (size_t k = window; k-- > 0;) {
        entries_[t * window + k].owner = t;
        free_[t].push_back(&entries_[t * window + k]);
      }
    }
  }

  // Runs every item on 'free_.size()' threads: this one (thread 0, which
  // also consumes) and the helpers it starts.
  void Run() {
    std::vector<std::thread> helpers;
    helpers.reserve(free_.size() - 1);
    for (size_t t = 1; t < free_.size(); ++t) {
      helpers.emplace_back([this, t] { Help(t); });
    }
    ComputeAndConsume();
    for (std::thread& helper : helpers) helper.join();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  // A computed result in the storage of the thread that computed it.
  struct Entry {
    Result result;
    size_t owner = 0;  // The thread whose free list it returns to.
  };

  // Under the lock: whether item next_to_start_ may start now.
  bool CanStart() const {
    return next_to_start_ < count_ &&
           next_to_start_ < next_to_consume_ + window_;
  }

  // Under the lock, with CanStart(): takes the next index and an entry of
  // thread t for it (one is free: at most 'window' items are in flight).
  Entry* Take(size_t t, size_t* index) {
    *index = next_to_start_++;
    Entry* entry = free_[t].back();
    free_[t].pop_back();
    return entry;
  }

  // Computes item 'index' into 'entry' with the lock released (the
  // assignment destroys the entry's previous, spent result on this thread)
  // and files it; false after a failure (the run is stopped).
  bool ComputeInto(size_t index,
                   Entry* entry,
                   std::unique_lock<std::mutex>* lock) {
    lock->unlock();
    try {
      entry->result = compute_(index);
    } catch (...) {
      lock->lock();
      Fail(std::current_exception());
      return false;
    }
    lock->lock();
    ring_[index % window_] = entry;
    return true;
  }

  // A helper thread t: computes the next index inside the window until the
  // run stops (every item consumed, or a failure), then destroys the spent
  // results it computed. Wakes the calling thread only when the item it
  // waits for is filed.
  void Help(size_t t) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      while (!stop_ && !CanStart()) {
        ++helpers_waiting_;
        window_moved_.wait(lock);
        --helpers_waiting_;
      }
      if (stop_) break;
      size_t index;
      Entry* entry = Take(t, &index);
      if (!ComputeInto(index, entry, &lock)) break;
      if (caller_waiting_ && index == next_to_consume_) {
        result_ready_.notify_one();
      }
    }
    // Entries on the free list are this thread's alone; the others (filed
    // but not consumed after a failure) go with the run.
    const std::vector<Entry*> spent = free_[t];
    lock.unlock();
    for (Entry* entry : spent) entry->result = Result();
  }

  // The calling thread (thread 0): consumes the next result when it is
  // ready, else computes the next item when the window allows, else waits.
  void ComputeAndConsume() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      const size_t slot = next_to_consume_ % window_;
      if (Entry* entry = ring_[slot]) {
        ring_[slot] = nullptr;
        if (!ConsumeOne(entry, &lock)) return;
        continue;
      }
      if (CanStart()) {
        size_t index;
        Entry* entry = Take(0, &index);
        if (!ComputeInto(index, entry, &lock)) return;
        continue;
      }
      caller_waiting_ = true;
      result_ready_.wait(lock);
      caller_waiting_ = false;
    }
  }

  // Hands 'entry' (item next_to_consume_) to consume with the lock released;
  // then returns the entry to its owner and moves the window on. False when
  // the run is over (every item consumed, or consume threw).
  bool ConsumeOne(Entry* entry, std::unique_lock<std::mutex>* lock) {
    lock->unlock();
    try {
      consume_(next_to_consume_, std::move(entry->result));
    } catch (...) {
      lock->lock();
      Fail(std::current_exception());
      return false;
    }
    lock->lock();
    free_[entry->owner].push_back(entry);
    if (++next_to_consume_ == count_) {
      stop_ = true;
      window_moved_.notify_all();
      return false;
    }
    if (helpers_waiting_ > 0 && CanStart()) window_moved_.notify_one();
    return true;
  }

  // Under the lock: keeps the first failure and stops every thread.
  void Fail(std::exception_ptr failure) {
    if (!failure_) failure_ = failure;
    stop_ = true;
    window_moved_.notify_all();
    result_ready_.notify_all();
  }

  const size_t count_;
  const size_t window_;
  const Compute& compute_;
  const Consume& consume_;
  std::mutex mutex_;
  std::condition_variable result_ready_;  // Helpers -> calling thread.
  std::condition_variable window_moved_;  // Calling thread -> helpers.
  // Item i's entry once computed, at i % window (no two items in flight
  // share a slot: they lie in [next_to_consume_, next_to_consume_ + window)).
  std::vector<Entry*> ring_;
  std::vector<Entry> entries_;             // window per thread.
  std::vector<std::vector<Entry*>> free_;  // Per thread: its unused entries.
  size_t next_to_start_ = 0;
  size_t next_to_consume_ = 0;
  size_t helpers_waiting_ = 0;
  bool caller_waiting_ = false;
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
  const size_t num_threads = std::min<size_t>(size_t(jobs), count);
  OrderedRun<Result, Compute, Consume> run(
      count, window, num_threads, compute, consume);
  run.Run();
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_ORDERED_PARALLEL_H_
