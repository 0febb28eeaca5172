// The statistics of a large sparse network through the dense and the sparse form of the reduced
// camera system (not a test: no assertions, run by hand, one form per process so that each peak
// memory is its own).
//
//   build/release/tests/bench/rtcal_sparse_statistics_bench --form dense|sparse
//       [--images N] [--targets N] [--rays N] [--threads N]
//
// A convergent ring (tests/adjust/simulated_network.h) of N images whose targets are each kept in
// `rays` neighbouring images only: a strip's sparse reduced system on a ring's geometry, four
// fixed control points, self-calibration. Adjusted by Ceres' sparse Schur with the covariance of
// everything (points, images, the camera, every observation's redundancy number); it prints the
// solve and statistics times, the peak resident memory and figures to compare the two forms by.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <sys/resource.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"

#include "../adjust/simulated_network.h"

int main(int argc, char** argv) {
  rtcal::test::NetworkSpec spec;
  spec.images = 400;
  spec.targets = 8000;
  spec.self_calibration = true;
  int rays = 6, threads = 2;
  const char* form = "sparse";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--form")) {
      form = argv[i + 1];
      if (std::strcmp(form, "dense") && std::strcmp(form, "sparse")) {
        std::fprintf(stderr, "--form must be dense or sparse, got %s\n", form);
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--images")) {
      spec.images = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--targets")) {
      spec.targets = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--rays")) {
      rays = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--threads")) {
      threads = std::atoi(argv[i + 1]);
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  try {
    rtcal::test::SimulatedNetwork simulated = rtcal::test::SimulateConvergentNetwork(spec);
    rtcal::test::KeepNeighbouringRays(rays, &simulated);
    rtcal::adjust::AdjustmentOptions options;
    options.num_threads = threads;
    options.linear_solver = rtcal::adjust::LinearSolver::kSparseSchur;
    options.statistics_form = !std::strcmp(form, "dense")
                                  ? rtcal::adjust::ReducedSystemForm::kDense
                                  : rtcal::adjust::ReducedSystemForm::kSparse;
    const rtcal::adjust::AdjustmentResult result =
        rtcal::adjust::AdjustBundle(simulated.network, options);
    double redundancy_numbers = 0.0;
    for (const auto& r : result.residuals) redundancy_numbers += r.redundancy;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf(
        "%d images, %d targets, %zu image points, %d rays; statistics %s: solve %.2f s, "
        "statistics %.2f s, peak %.0f MiB; sigma0 %.9f, sum of redundancy numbers %.6f of %d, "
        "point 0 sigma_x %.9g m, image 0 sigma %.9g\n",
        spec.images, spec.targets, simulated.network.image_points.size(), rays,
        result.solver.statistics_form.c_str(), result.solver.solve_seconds,
        result.solver.covariance_seconds, usage.ru_maxrss / 1024.0, result.statistics.sigma0,
        redundancy_numbers, result.statistics.redundancy,
        std::sqrt(result.points[0].covariance(0, 0)), std::sqrt(result.images[0].covariance(0, 0)));
  } catch (const rtcal::Error& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  return 0;
}
