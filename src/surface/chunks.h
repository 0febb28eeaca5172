#pragma once

// Passes over the surface fits' points in fixed chunks (private header): each chunk's partial
// result is formed on some thread and the caller combines them in chunk order, so that sums — and
// the fits — come out the same to the bit on any number of threads.

#include <algorithm>
#include <vector>

#include "rtcal/core/parallel.h"

namespace rtcal::surface::internal {

// Observations per chunk of a pass.
constexpr int kChunkSize = 4096;

// Runs work(begin, end) → Result over the observations [0, size) in chunks of kChunkSize, on
// `threads` threads, and returns the chunks' results in order, so that a caller summing them in
// that order gets the same bits on any number of threads.
template <typename Result, typename Work>
std::vector<Result> ForEachChunk(int size, int threads, const Work& work) {
  const int chunks = (size + kChunkSize - 1) / kChunkSize;
  std::vector<Result> results(static_cast<std::size_t>(chunks));
  ParallelFor(threads, results.size(), [&](int, std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      const int begin = static_cast<int>(c) * kChunkSize;
      results[c] = work(begin, std::min(size, begin + kChunkSize));
    }
  });
  return results;
}

// The sum of work(begin, end) over the chunks of [0, size), added to `zero` in chunk order
// (ForEachChunk): a pass's sums, the same on any number of threads.
template <typename Result, typename Work>
Result SumOverChunks(int size, int threads, Result zero, const Work& work) {
  for (const Result& part : ForEachChunk<Result>(size, threads, work)) zero += part;
  return zero;
}

}  // namespace rtcal::surface::internal
