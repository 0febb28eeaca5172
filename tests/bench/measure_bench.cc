// Time of the automatic measurement (orientation by the coded targets, dot matching, driveback)
// for 50 images of a 12 m dish with about 2,000 dots each, synthetic detections (not a test: no
// assertions).
//   build/release/tests/bench/rtcal_measure_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include "rtcal/measure/automatic_measurement.h"

#include "dish_scene.h"

namespace {

using namespace rtcal;

void BM_MeasureAutomatically(benchmark::State& state) {
  measure::testing::DishSceneOptions options;
  options.cameras = static_cast<int>(state.range(0));
  const measure::testing::DishScene scene = measure::testing::MakeDishScene(options);
  std::size_t dots = 0;
  for (const auto& image : scene.images) dots += image.dots.size();
  std::size_t matched = 0;
  for (auto _ : state) {
    const measure::AutomaticMeasurement m =
        measure::MeasureAutomatically(scene.images, scene.known);
    matched = 0;
    for (const auto& image : m.images) matched += image.points.size();
    benchmark::DoNotOptimize(matched);
  }
  state.counters["images"] = static_cast<double>(scene.images.size());
  state.counters["dots/image"] = static_cast<double>(dots) / scene.images.size();
  state.counters["matched"] = static_cast<double>(matched);
}
BENCHMARK(BM_MeasureAutomatically)->Arg(50)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
