#pragma once

/// \file
/// Splitting a loop over std::threads: the library's one way of running work in parallel (the
/// normal equations of the bundle adjustment, the surface fits' passes over their points).
///
///     rtcal::ParallelFor(threads, points.size(), [&](int thread, std::size_t begin,
///                                                    std::size_t end) { … });
///
/// Each range runs on its own thread (the first on the caller's); an exception thrown in any range
/// is rethrown in the caller after every range has ended, so work may throw `rtcal::Error` as
/// anywhere else (a std::thread that throws would terminate the process).

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace rtcal {

/// `requested` threads, or as many as the machine has when `requested` ≤ 0.
inline int ResolveThreads(int requested) {
  return requested > 0 ? requested
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Runs work(thread, begin, end) over `threads` contiguous ranges whose limits are bounds(t) for
/// t = 0 … threads.
template <typename Bounds, typename Work>
void ParallelRanges(int threads, const Bounds& bounds, const Work& work) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  const auto run = [&](int t) {
    try {
      work(t, bounds(t), bounds(t + 1));
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(run, t);
  run(0);
  for (std::thread& worker : workers) worker.join();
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

}  // namespace rtcal
