// Benchmarks of the surface solvers on large point sets (not tests: no assertions).
//   build/release/tests/bench/rtcal_surface_bench --benchmark_counters_tabular=true
// The fits use every core (num_threads 0); the targets of issue 24 are for two.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "rtcal/core/measured_point.h"
#include "rtcal/surface/panels.h"
#include "rtcal/surface/paraboloid.h"
#include "rtcal/surface/quadric_fit.h"

namespace {

// A 12 m dish (f = 4.8 m) with 0.5 mm normal noise, tilted and shifted.
rtcal::MeasuredPoints Dish(int n) {
  std::mt19937 rng(1959);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> noise(0, 0.5e-3);
  rtcal::MeasuredPoints points(n);
  const double f = 4.8, c = std::cos(0.02), s = std::sin(0.02);
  for (int i = 0; i < n; ++i) {
    const double r = 6 * std::sqrt(unit(rng)), phi = 2 * M_PI * unit(rng);
    const double x = r * std::cos(phi), y = r * std::sin(phi), z = r * r / (4 * f) + noise(rng);
    points[i].id = std::to_string(i);
    points[i].position_m = Eigen::Vector3d(x, c * y - s * z + 0.1, s * y + c * z + 2.0);
  }
  return points;
}

void BM_AlgebraicQuadricFit(benchmark::State& state) {
  const rtcal::MeasuredPoints points = Dish(static_cast<int>(state.range(0)));
  rtcal::surface::QuadricFitOptions options;
  options.geometric_refinement = false;
  for (auto _ : state) benchmark::DoNotOptimize(rtcal::surface::FitQuadric(points, options));
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_GeometricQuadricFit(benchmark::State& state) {
  const rtcal::MeasuredPoints points = Dish(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rtcal::surface::FitQuadric(points));
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ParaboloidFit(benchmark::State& state) {
  const rtcal::MeasuredPoints points = Dish(static_cast<int>(state.range(0)));
  rtcal::surface::ParaboloidFitOptions options;
  // range(1): 0 no snooping, 1 each test at α = 0.001, 2 the family of tests at α = 0.001.
  options.snooping_alpha = state.range(1) ? 0.001 : 0.0;
  if (state.range(1) == 2) options.snooping_level = rtcal::SnoopingLevel::kFamily;
  rtcal::surface::ParaboloidFit fit;
  for (auto _ : state)
    benchmark::DoNotOptimize(fit = rtcal::surface::FitParaboloid(points, options));
  // What snooping does to a blunder-free set: about α·n points set aside per test, about none for
  // the family.
  state.counters["set_aside"] = static_cast<double>(fit.blunders.size());
  state.counters["iterations"] = fit.iterations;
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

// A dish of `rings` rings 110 m / rings wide, each cut into sectors about as long as they are
// wide (range 1 = 0), or into sectors 40 times thinner (range 1 = 1): ~38,000 panels at 110
// rings, Arecibo's count.
rtcal::surface::PanelLayout Layout(int rings, bool thin) {
  std::vector<double> radii{0};
  std::vector<int> sectors;
  const double width = 110.0 / rings;
  for (int k = 0; k < rings; ++k) {
    radii.push_back(width * (k + 1));
    const int square = std::max(3, static_cast<int>(std::lround(2 * M_PI * (k + 0.5))));
    sectors.push_back(thin ? square * 40 / rings + 3 : square);
  }
  return rtcal::surface::RingSectorLayout(radii, sectors, 0.01);
}

// The layout's check: its panels' problems and overlaps (what reading a layout file does).
void BM_PanelLayoutCheck(benchmark::State& state) {
  const rtcal::surface::PanelLayout layout =
      Layout(static_cast<int>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(layout.FirstProblem());
  state.counters["panels"] = static_cast<double>(layout.panels.size());
  state.counters["panels/s"] = benchmark::Counter(static_cast<double>(layout.panels.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

// 10⁵ points of a 110 m dish assigned to panels and fitted panel by panel (`AnalysePanels`),
// against assigning them alone by `PanelLayout::PanelAt`'s scan of the panels (range 1 = 1).
void BM_PanelAnalysis(benchmark::State& state) {
  rtcal::surface::PanelOptions options;
  options.layout = Layout(static_cast<int>(state.range(0)), false);
  std::mt19937 rng(38778);
  std::uniform_real_distribution<double> unit(0, 1);
  const double f = 132.6;  // Arecibo's was spherical; a paraboloid of its size here
  rtcal::MeasuredPoints points(100000);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double r = 110 * std::sqrt(unit(rng)), phi = 2 * M_PI * unit(rng);
    points[i].id = std::to_string(i);
    points[i].position_m = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), r * r / (4 * f));
  }
  rtcal::surface::Paraboloid reference;
  reference.focal_length_m = f;
  for (auto _ : state) {
    if (state.range(1)) {
      int found = 0;
      for (const rtcal::MeasuredPoint& p : points) {
        found += options.layout.PanelAt(p.position_m.head<2>()) >= 0;
      }
      benchmark::DoNotOptimize(found);
    } else {
      benchmark::DoNotOptimize(
          rtcal::surface::AnalysePanels(points, reference, reference, options));
    }
  }
  state.counters["panels"] = static_cast<double>(options.layout.panels.size());
}

BENCHMARK(BM_PanelLayoutCheck)
    ->Args({11, 0})
    ->Args({35, 0})
    ->Args({110, 0})
    ->Args({110, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PanelAnalysis)
    ->Args({11, 0})
    ->Args({11, 1})
    ->Args({35, 0})
    ->Args({35, 1})
    ->Args({110, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_AlgebraicQuadricFit)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeometricQuadricFit)
    ->Arg(10000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_ParaboloidFit)
    ->Args({10000, 0})
    ->Args({1000000, 0})
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
