#include "rtcal/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"

namespace rtcal {
namespace {

TEST(ParallelFor, CoversEveryItemOnceInContiguousRanges) {
  for (const int threads : {1, 2, 3, 8}) {
    for (const std::size_t count :
         {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1000}}) {
      std::vector<int> seen(count, 0);
      std::atomic<int> ranges{0};
      ParallelFor(threads, count, [&](int, std::size_t begin, std::size_t end) {
        ++ranges;
        for (std::size_t i = begin; i < end; ++i) ++seen[i];
      });
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(count));
      EXPECT_LE(ranges.load(), std::max<int>(1, std::min<int>(threads, static_cast<int>(count))));
    }
  }
}

TEST(ParallelFor, RethrowsTheFirstRangesErrorAfterAllHaveEnded) {
  std::atomic<int> finished{0};
  try {
    ParallelFor(4, 4, [&](int thread, std::size_t, std::size_t) {
      if (thread == 1) throw GeometryError("range 1");
      if (thread == 3) throw std::runtime_error("range 3");
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const GeometryError& e) {
    EXPECT_STREQ(e.what(), "range 1");
  }
  EXPECT_EQ(finished.load(), 2);
}

TEST(ResolveThreads, ZeroMeansTheMachine) {
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_EQ(ResolveThreads(0), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_GE(ResolveThreads(-1), 1);
}

// The advice never changes contents, whatever the size or alignment.
TEST(AssignLarge, HoldsTheValuesAndKeepsCapacityForReuse) {
  std::vector<double> v;
  AssignLarge(v, 3'000'000, 2.5);
  ASSERT_EQ(v.size(), 3'000'000u);
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), 0.0), 7.5e6);
  const double* storage = v.data();
  AssignLarge(v, 1000, -1.0);
  EXPECT_EQ(v.data(), storage) << "a smaller size reuses the storage";
  EXPECT_EQ(v, std::vector<double>(1000, -1.0));
  char small[100];
  AdviseHugePages(small + 1, sizeof small - 1);
  AdviseHugePages(nullptr, 1 << 22);
}

}  // namespace
}  // namespace rtcal
