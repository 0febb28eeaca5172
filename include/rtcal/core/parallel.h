#pragma once

/// \file
/// Splitting a loop over threads: the library's one way of running work in parallel (the
/// normal equations of the bundle adjustment, the surface fits' passes over their points).
///
///     rtcal::ParallelFor(threads, points.size(), [&](int thread, std::size_t begin,
///                                                    std::size_t end) { … });
///
/// Each range runs on its own thread (the first on the caller's); an exception thrown in any range
/// is rethrown in the caller after every range has ended, so work may throw `rtcal::Error` as
/// anywhere else (a std::thread that throws would terminate the process).
///
/// The threads are a process-wide pool, started on first use and kept: an adjustment splits a
/// few loops per iteration, and starting threads for each cost more than small problems' loops
/// (tens of microseconds a thread on a VM). A call made while the pool is busy (from another
/// thread of the caller's program, or from inside a range) gets threads of its own, as before
/// the pool; a forked child starts a pool of its own.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "rtcal/export.h"

namespace rtcal {

/// `requested` threads, or as many as the machine has when `requested` ≤ 0.
inline int ResolveThreads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

namespace internal {

/// Runs task(context, t) for t = 0 … count − 1, t = 0 on the calling thread and the others each
/// on a thread of its own, and returns when all have returned. `task` must not throw.
RTCAL_EXPORT void RunOnThreads(int count, void (*task)(void* context, int t), void* context);

}  // namespace internal

/// Runs work(thread, begin, end) over `threads` contiguous ranges whose limits are bounds(t) for
/// t = 0 … threads.
template <typename Bounds, typename Work>
void ParallelRanges(int threads, const Bounds& bounds, const Work& work) {
  threads = std::max(1, threads);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const auto run = [&](int t) {
    try {
      work(t, bounds(t), bounds(t + 1));
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  if (threads == 1) {
    run(0);
  } else {
    using Run = decltype(run);
    internal::RunOnThreads(
        threads, [](void* context, int t) { (*static_cast<const Run*>(context))(t); },
        const_cast<void*>(static_cast<const void*>(&run)));
  }
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

/// `count` items in at most `threads` equal ranges (never more ranges than items).
template <typename Work>
void ParallelFor(int threads, std::size_t count, const Work& work) {
  threads = std::max(1, std::min(threads, static_cast<int>(std::min<std::size_t>(count, 1 << 30))));
  ParallelRanges(
      threads, [&](int t) { return count * static_cast<std::size_t>(t) / threads; }, work);
}

/// The items [0, n) in at most `threads` contiguous ranges of about equal weight, `prefix` being
/// the n + 1 running sums of the items' weights (prefix[0] = 0, non-decreasing): for loops whose
/// items cost unequal amounts (points seen by different numbers of images).
template <typename T, typename Work>
void ParallelForWeighted(int threads, const std::vector<T>& prefix, const Work& work) {
  const std::size_t count = prefix.empty() ? 0 : prefix.size() - 1;
  threads = std::max(1, std::min(threads, static_cast<int>(std::min<std::size_t>(count, 1 << 30))));
  const double total = count == 0 ? 0.0 : static_cast<double>(prefix.back());
  ParallelRanges(
      threads,
      [&](int t) {
        if (t == 0) return std::size_t{0};
        if (t == threads) return count;
        // The limit whose running sum is nearest this range's share.
        const double target = total * t / threads;
        std::size_t i =
            static_cast<std::size_t>(std::lower_bound(prefix.begin(), prefix.end(), target,
                                                      [](const T& value, double bound) {
                                                        return static_cast<double>(value) < bound;
                                                      }) -
                                     prefix.begin());
        if (i > count || (i > 0 && target - static_cast<double>(prefix[i - 1]) <
                                       static_cast<double>(prefix[i]) - target)) {
          --i;
        }
        return i;
      },
      work);
}

}  // namespace rtcal
