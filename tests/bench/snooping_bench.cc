// Data snooping's cost and outcome on simulated networks (not a test: no assertions, run by hand).
//
//   build/release/tests/bench/rtcal_snooping_bench [--threads N]
//
// A 32-image, 300-target convergent network with 50 planted blunders (10–50 σ in one image
// coordinate) and a blunder-free 50-image, 2,000-target one (tests/adjust/simulated_network.h),
// each adjusted with covariance: without snooping (the baseline of the same run), with Baarda's
// one removal per round, with several per round (max_per_round 0), and at a family-wise level.
// It prints wall time and its ratio to the baseline, rounds (solves), removals, blunders found and
// the χ² test.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"

#include "../adjust/simulated_network.h"

namespace {

using rtcal::adjust::AdjustmentOptions;
using rtcal::adjust::AdjustmentResult;
using rtcal::adjust::Network;

struct Variant {
  const char* name;
  bool snooping;
  double alpha;
  rtcal::adjust::SnoopingLevel level;
  int max_per_round;
};

void Bench(const char* title, const Network& network, const std::set<std::size_t>& blunders,
           const std::vector<Variant>& variants, int threads) {
  std::printf("%s: %zu images, %zu points, %zu image points, %zu planted blunders\n", title,
              network.images.size(), network.points.size(), network.image_points.size(),
              blunders.size());
  std::printf("  %-34s %9s %7s %7s %8s %6s %s\n", "variant", "wall s", "ratio", "rounds", "removed",
              "found", "chi2");
  double baseline = 0.0;
  for (const Variant& v : variants) {
    AdjustmentOptions options;
    options.num_threads = threads;
    options.data_snooping.enabled = v.snooping;
    options.data_snooping.alpha = v.alpha;
    options.data_snooping.level = v.level;
    options.data_snooping.max_per_round = v.max_per_round;
    const auto start = std::chrono::steady_clock::now();
    const AdjustmentResult result = rtcal::adjust::AdjustBundle(network, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (baseline == 0.0) baseline = seconds;
    std::size_t found = 0;
    for (const auto& r : result.removed) found += blunders.count(static_cast<std::size_t>(r.index));
    std::printf("  %-34s %9.2f %7.2f %7d %8zu %6zu %s (sigma0 %.3f)\n", v.name, seconds,
                seconds / baseline, result.solver.solves, result.removed.size(), found,
                result.statistics.chi_square_passed ? "passed" : "failed",
                result.statistics.sigma0);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--threads N]\n", argv[0]);
      return 2;
    }
  }
  using L = rtcal::adjust::SnoopingLevel;
  try {
    rtcal::test::NetworkSpec spec;
    spec.images = 32;
    spec.targets = 300;
    spec.seed = 32;
    Network network = rtcal::test::SimulateConvergentNetwork(spec).network;
    std::mt19937_64 random(32);
    std::uniform_int_distribution<std::size_t> pick(0, network.image_points.size() - 1);
    std::uniform_real_distribution<double> size(10.0, 50.0);
    std::set<std::size_t> blunders;
    while (blunders.size() < 50) blunders.insert(pick(random));
    for (const std::size_t k : blunders) {
      const double sign = random() % 2 == 0 ? 1.0 : -1.0;
      network.image_points[k].point_in_image_m[static_cast<int>(random() % 2)] +=
          sign * size(random) * spec.image_sigma_m;
    }
    Bench("32 x 300 with blunders", network, blunders,
          {{"no snooping", false, 0.001, L::kPerTest, 1},
           {"alpha 0.001 per test, 1 per round", true, 0.001, L::kPerTest, 1},
           {"alpha 0.001 per test, batched", true, 0.001, L::kPerTest, 0},
           {"alpha 0.05 family, batched", true, 0.05, L::kFamily, 0}},
          threads);

    spec.images = 50;
    spec.targets = 2000;
    spec.seed = 50;
    Bench("50 x 2000 blunder-free", rtcal::test::SimulateConvergentNetwork(spec).network, {},
          {{"no snooping", false, 0.001, L::kPerTest, 1},
           {"alpha 0.001 per test, batched", true, 0.001, L::kPerTest, 0},
           {"alpha 0.05 family, 1 per round", true, 0.05, L::kFamily, 1},
           {"alpha 0.05 family, batched", true, 0.05, L::kFamily, 0}},
          threads);
  } catch (const rtcal::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
