// Throughput of tag detection with refinement on a 24-megapixel image holding 200 tags (not a
// test: no assertions).
//   build/release/tests/bench/rtcal_targets_bench --benchmark_counters_tabular=true
// Arguments: apriltag threads, decimation ×10 (the refinement is single-threaded, full size).

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/targets/tag_detector.h"
#include "rtcal/targets/tag_renderer.h"

namespace {

using namespace rtcal;

// 6000 × 4000 px of 3.9 µm behind a 24 mm lens, 3 m from a 20 × 10 board of 73 mm tags
// (about 150 px each), tilted 20°, with blur and noise.
const targets::GreyImage& Scene() {
  static const targets::GreyImage image = [] {
    const camera::DigitalSensor sensor(6000, 4000, 3.9e-6, 3.9e-6);
    const camera::CollinearityModel model({24e-3, 0.0, 0.0, -1.0e2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    const double pitch = 0.117;
    const Eigen::Vector3d centre(9.5 * pitch, 4.5 * pitch, 0.0);
    const Eigen::Matrix3d tilt =
        Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()).toRotationMatrix();
    // Camera looking along +z of the board (the printed faces are towards −z).
    const Eigen::Vector3d camera_centre = centre + tilt * Eigen::Vector3d(0, 0, -3.0);
    const Eigen::Quaterniond cam_from_world(tilt.transpose());
    targets::TagRenderCamera camera{model, sensor,
                                    Rigid3d::FromRotationAndCentre(cam_from_world, camera_centre)};
    targets::TagRenderOptions options;
    options.supersampling = 2;
    options.blur_sigma_px = 0.8;
    options.noise_sigma = 0.01;
    return targets::RenderTags(targets::TagsOnPlane(20, 10, 0, pitch, 0.073), camera, options)
        .image;
  }();
  return image;
}

void BM_DetectTags24MP(benchmark::State& state) {
  const targets::GreyImage& image = Scene();
  targets::TagDetectorOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.decimate = state.range(1) / 10.0;
  const targets::TagDetector detector(options);
  std::size_t tags = 0;
  for (auto _ : state) {
    const auto found = detector.Detect(image);
    tags = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["tags"] = static_cast<double>(tags);
  state.counters["images/s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_DetectTags24MP)
    ->Args({1, 10})
    ->Args({2, 10})
    ->Args({2, 20})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

BENCHMARK_MAIN();
