// Fuzz target: the retro-reflective dot detector (DetectDots).
//
// Random pixels almost never hold a dot, so the input edits a picture that does: three dots of
// 8 … 12 px drawn by DrawDots on a dark background (80 × 64 px), blurred and noisy, rendered
// once. Input bytes 0–2 place a patch (left, top, width; the height follows from the length)
// and the rest are its grey values, row by row, clipped at the image border. Byte 3 chooses:
// bit 0 the centre method, bit 1 whether the patch replaces or adds to the picture, bit 2 a
// 16-bit scale (the values divided by 257, as a 16-bit file of the 8-bit picture reads), bit 3
// two threads, bits 4–7 the smallest accepted diameter (1 … 16 px). An empty input detects the
// picture as rendered.
#include <stdexcept>

#include "rtcal/targets/dot_detector.h"
#include "rtcal/targets/dot_renderer.h"
#include "rtcal/targets/tag_renderer.h"

#include "fuzz_support.h"
#include "image_patch.h"

namespace {

using namespace rtcal;
using namespace rtcal::targets;

constexpr int kWidth = 80;
constexpr int kHeight = 64;

const GreyImage& Picture() {
  static const GreyImage picture = [] {
    // An ideal camera at the origin looking along +z; dots 10 m away, facing it.
    const camera::DigitalSensor sensor(kWidth, kHeight, 10e-6, 10e-6);
    const TagRenderCamera camera{camera::CollinearityModel::Ideal(10e-3), sensor, {}};
    const Eigen::Vector3d towards(0.0, 0.0, -1.0);
    const std::vector<SceneDot> dots = {{{-0.2, -0.1, 10.0}, towards, 0.10},
                                        {{0.15, -0.12, 10.0}, towards, 0.08},
                                        {{0.02, 0.15, 10.0}, towards, 0.12}};
    GreyImage image(kWidth, kHeight, 0.03f);
    DrawDots(image, dots, {}, camera);
    TagRenderOptions degrade;
    degrade.blur_sigma_px = 0.7;
    degrade.noise_sigma = 0.01;
    DegradeImage(image, degrade);
    return image;
  }();
  return picture;
}

}  // namespace

void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) {
  GreyImage image = Picture();
  DotDetectorOptions options;
  if (size >= 4) {
    options.method = (data[3] & 1) ? DotCentreMethod::kGreyCentroid : DotCentreMethod::kEllipseFit;
    options.threads = (data[3] & 8) ? 2 : 1;
    options.min_diameter_px = 1 + (data[3] >> 4);
    fuzz::ApplyPatch(data, size, (data[3] & 2) != 0, &image);
    if (data[3] & 4) {
      for (float& value : image.values) value /= 257.0f;
      options.min_contrast = 0.05 / 257.0;
    }
  }
  const DotDetection found = DetectDots(image, options);
  for (const DotObservation& dot : found.dots) {
    if (!dot.centre_px.allFinite() || !(dot.sigma_px >= 0)) {
      throw std::runtime_error("DetectDots: a dot without a finite centre and sigma");
    }
  }
  // The picture as rendered must show its three dots, or the target fuzzes nothing: the
  // harness's failure, so not an rtcal::Error.
  if (size == 0 && found.dots.size() != 3) {
    throw std::runtime_error("fuzz harness: the rendered dots are not detected");
  }
}
