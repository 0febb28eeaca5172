#include "rtcal/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

// Each range on a thread of its own, the first on the caller's: a range that waits for all the
// others to have started would hang if two ranges shared a thread.
TEST(ParallelFor, RunsEachRangeOnItsOwnThreadTheFirstOnTheCallers) {
  for (int round = 0; round < 50; ++round) {  // the pool's threads, started once, reused
    const int threads = 2 + round % 3;
    std::atomic<int> started{0};
    std::vector<std::thread::id> ids(static_cast<std::size_t>(threads));
    ParallelFor(threads, static_cast<std::size_t>(threads), [&](int t, std::size_t, std::size_t) {
      ids[static_cast<std::size_t>(t)] = std::this_thread::get_id();
      ++started;
      while (started.load() < threads) std::this_thread::yield();
    });
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.end()).size(),
              static_cast<std::size_t>(threads));
  }
}

// A range that splits a loop of its own, and callers on several threads at once: the pool is
// taken by one of them, the others get threads of their own, and none waits for another.
TEST(ParallelFor, NestedAndConcurrentCallsEachCoverTheirItems) {
  constexpr std::size_t kInner = 100;
  std::vector<std::atomic<int>> seen(4 * 3 * kInner);
  const auto nested = [&](std::size_t base) {
    ParallelFor(3, 3, [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        ParallelFor(2, kInner, [&](int, std::size_t b, std::size_t e) {
          for (std::size_t j = b; j < e; ++j) ++seen[base + i * kInner + j];
        });
      }
    });
  };
  std::vector<std::thread> callers;
  for (std::size_t c = 0; c < 4; ++c) callers.emplace_back(nested, c * 3 * kInner);
  for (std::thread& caller : callers) caller.join();
  for (const std::atomic<int>& count : seen) EXPECT_EQ(count.load(), 1);
}

// A forked child has none of its parent's threads: its loops run on a pool of its own.
TEST(ParallelFor, WorksInAForkedChild) {
  std::atomic<int> sum{0};
  ParallelFor(3, 30, [&](int, std::size_t begin, std::size_t end) {
    sum += static_cast<int>(end - begin);
  });
  ASSERT_EQ(sum.load(), 30);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::atomic<int> child_sum{0};
    ParallelFor(3, 30, [&](int, std::size_t begin, std::size_t end) {
      child_sum += static_cast<int>(end - begin);
    });
    _exit(child_sum.load() == 30 ? 0 : 1);
  }
  // A child waiting for threads it does not have would hang: given 30 s, then killed.
  int status = 0;
  pid_t done = 0;
  for (int wait = 0; wait < 3000 && done == 0; ++wait) {
    done = waitpid(child, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (done == 0) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    FAIL() << "the forked child's loop did not finish in 30 s";
  }
  ASSERT_EQ(done, child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// Ranges of about equal weight: with weights 1 … n the split points are where the running sum
// passes each share, and every item is covered once.
TEST(ParallelForWeighted, SplitsByWeightAndCoversEveryItemOnce) {
  for (const int threads : {1, 2, 3, 7}) {
    for (const std::size_t count :
         {std::size_t{0}, std::size_t{1}, std::size_t{4}, std::size_t{500}}) {
      std::vector<double> prefix(count + 1, 0.0);
      for (std::size_t i = 0; i < count; ++i)
        prefix[i + 1] = prefix[i] + static_cast<double>(i + 1);
      std::vector<int> seen(count, 0);
      std::vector<double> weight(static_cast<std::size_t>(threads), 0.0);
      ParallelForWeighted(threads, prefix, [&](int t, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++seen[i];
        weight[static_cast<std::size_t>(t)] = prefix[end] - prefix[begin];
      });
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(count));
      if (count == 500) {
        const double share = prefix.back() / threads;
        for (const double w : weight) EXPECT_NEAR(w, share, 501.0) << threads << " threads";
      }
    }
  }
  // Integer running sums (observation counts per group; weights 10, 0, 0, 30) split the same
  // way, at the limit nearest the half.
  const std::vector<int> counts = {0, 10, 10, 10, 40};
  std::vector<std::pair<std::size_t, std::size_t>> ranges(2);
  ParallelForWeighted(2, counts, [&](int t, std::size_t begin, std::size_t end) {
    ranges[static_cast<std::size_t>(t)] = {begin, end};
  });
  EXPECT_EQ(ranges[0], std::make_pair(std::size_t{0}, std::size_t{3}));
  EXPECT_EQ(ranges[1], std::make_pair(std::size_t{3}, std::size_t{4}));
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
