// Throughput of the retro-reflective dot detector on a 45-megapixel image (8256 × 5504) of the
// 12 m dish survey (tests/targets/dish_survey.h: about 1,900 dots in view, 40 tags, the feed
// legs, blur 0.7 px, 1 % noise, 8 bits). Not a test: no assertions.
//   build/release/tests/bench/rtcal_dots_bench --benchmark_counters_tabular=true
// Arguments: centre method (0 grey centroid, 1 ellipse fit), threads.

#include <benchmark/benchmark.h>

#include "rtcal/targets/dot_detector.h"

#include "dish_survey.h"

namespace {

using namespace rtcal;

const targets::testing::DishImage& Scene() {
  static const targets::testing::DishImage image = [] {
    const targets::testing::DishSurvey survey = targets::testing::MakeDishSurvey({8256, 5504});
    return targets::testing::RenderDishImage(survey, 3);
  }();
  return image;
}

void BM_DetectDots45MP(benchmark::State& state) {
  const targets::GreyImage& image = Scene().image;
  targets::DotDetectorOptions options;
  options.method = state.range(0) == 0 ? targets::DotCentreMethod::kGreyCentroid
                                       : targets::DotCentreMethod::kEllipseFit;
  options.threads = static_cast<int>(state.range(1));
  std::size_t dots = 0;
  for (auto _ : state) {
    const targets::DotDetection found = targets::DetectDots(image, options);
    dots = found.dots.size();
    benchmark::DoNotOptimize(found.dots.data());
  }
  const double megapixels = 1e-6 * image.width_px * image.height_px;
  state.SetLabel(targets::DotCentreMethodName(options.method));
  state.counters["dots"] = static_cast<double>(dots);
  state.counters["MP/s"] =
      benchmark::Counter(megapixels, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["dots/s"] =
      benchmark::Counter(static_cast<double>(dots), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_DetectDots45MP)
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

BENCHMARK_MAIN();
