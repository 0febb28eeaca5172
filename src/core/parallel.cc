#include "rtcal/core/parallel.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include <pthread.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace rtcal::internal {
namespace {

// How long a thread that waits spins before it blocks: the loops of an adjustment follow each
// other within microseconds, and waking a blocked thread costs about as much again.
constexpr std::chrono::microseconds kSpin{50};

void Pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until done() or kSpin has passed; returns done(). With more threads than cores it yields
// instead of pausing: a thread that spun on its core would keep the one it waits for from
// running.
template <typename Done>
bool SpinUntil(const Done& done, bool oversubscribed) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int i = 0;; ++i) {
    if (done()) return true;
    if ((i & 15) == 15 && std::chrono::steady_clock::now() > until) return done();
    if (oversubscribed) {
      std::this_thread::yield();
    } else {
      Pause();
    }
  }
}

// More threads in a dispatch of `count` than the machine has cores.
bool Oversubscribed(int count) {
  static const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return count > cores;
}

// Set while this thread dispatches to the pool (a range of its own may call ParallelFor again:
// the pool's dispatch lock is then held by this thread).
thread_local bool dispatching = false;

// The pool: workers 1 … n, each running task(context, index) of every dispatch whose count
// exceeds its index. One dispatch at a time (dispatch_mutex_); a call that finds it taken is
// given threads of its own.
class ThreadPool {
 public:
  explicit ThreadPool(ThreadPool* parent) : before_fork(parent) {}

  /// In a forked child, the parent's pool: left alone, but kept reachable.
  ThreadPool* const before_fork;

  // Runs the dispatch and returns true, or returns false at once when the pool is busy.
  bool TryRun(int count, void (*task)(void*, int), void* context) {
    std::unique_lock<std::mutex> dispatch(dispatch_mutex_, std::try_to_lock);
    if (!dispatch.owns_lock()) return false;
    while (workers_ < count - 1) {
      // Started with the generation before this dispatch's, so that it takes this one; detached,
      // it lives as long as the process.
      std::thread(&ThreadPool::Work, this, workers_ + 1, generation_.load()).detach();
      ++workers_;
    }
    remaining_.store(count - 1, std::memory_order_relaxed);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      task_ = task;
      context_ = context;
      count_ = count;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    dispatching = true;
    task(context, 0);
    dispatching = false;
    const auto finished = [this] { return remaining_.load(std::memory_order_acquire) == 0; };
    if (!SpinUntil(finished, Oversubscribed(count))) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, finished);
    }
    return true;
  }

 private:
  void Work(int index, std::uint64_t seen) {
    int last_count = 0;  // of the last dispatch seen: whether it had more threads than cores
    for (;;) {
      const auto dispatched = [&] { return generation_.load(std::memory_order_acquire) != seen; };
      std::unique_lock<std::mutex> lock(mutex_);
      if (!dispatched()) {
        lock.unlock();
        SpinUntil(dispatched, Oversubscribed(last_count));
        lock.lock();
        wake_.wait(lock, dispatched);
      }
      // One consistent view of the dispatch (a later one cannot begin before this one's
      // workers have finished, but a worker outside it may read late).
      seen = generation_.load(std::memory_order_relaxed);
      void (*const task)(void*, int) = task_;
      void* const context = context_;
      const int count = count_;
      lock.unlock();
      last_count = count;
      if (index >= count) continue;
      task(context, index);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        const std::lock_guard<std::mutex> done_lock(mutex_);
        done_.notify_one();
      }
    }
  }

  std::mutex dispatch_mutex_;
  int workers_ = 0;
  std::mutex mutex_;  // guards the dispatch below and the waits
  std::condition_variable wake_;
  std::condition_variable done_;
  std::atomic<std::uint64_t> generation_{0};
  void (*task_)(void*, int) = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<int> remaining_{0};
};

std::mutex pool_mutex;
ThreadPool* pool = nullptr;  // never destroyed: its threads may be waiting when the process ends
ThreadPool* pool_before_fork = nullptr;

ThreadPool& Pool() {
  const std::lock_guard<std::mutex> lock(pool_mutex);
  if (pool == nullptr) {
    static const bool registered = [] {
      // A forked child has none of the parent's threads: it starts a pool of its own, and the
      // parent's copy, whose locks may be held, is left alone.
      pthread_atfork([] { pool_mutex.lock(); }, [] { pool_mutex.unlock(); },
                     [] {
                       pool_mutex.unlock();
                       if (pool != nullptr) pool_before_fork = pool;
                       pool = nullptr;
                     });
      return true;
    }();
    (void)registered;
    pool = new ThreadPool(pool_before_fork);
    pool_before_fork = nullptr;
  }
  return *pool;
}

}  // namespace

void RunOnThreads(int count, void (*task)(void*, int), void* context) {
  if (count <= 1) {
    if (count == 1) task(context, 0);
    return;
  }
  if (!dispatching && Pool().TryRun(count, task, context)) return;
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(count - 1));
  for (int t = 1; t < count; ++t) threads.emplace_back(task, context, t);
  task(context, 0);
  for (std::thread& thread : threads) thread.join();
}

}  // namespace rtcal::internal
