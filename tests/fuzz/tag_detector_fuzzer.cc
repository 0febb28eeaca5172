// Fuzz target: the image target detector (apriltag through TagDetector and MeasureTargets).
//
// Random pixels almost never hold a tag, so the input edits a picture that does: one tag36h11
// tag of a target field (40 px across), rendered once. One small tag, not a board: every path of
// the detector runs per tag, and the small picture gives eight times the inputs per second. Input bytes 0–2 place a patch (left, top, width; the
// height follows from the length) and the rest are its grey values, row by row, clipped at the
// image border. Byte 3's low bits choose the corner refinement and whether the patch replaces or
// adds to the picture. An empty input detects the picture as rendered.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rtcal/targets/image_targets.h"
#include "rtcal/targets/tag_detector.h"
#include "rtcal/targets/tag_renderer.h"
#include "rtcal/targets/target_field.h"

#include "fuzz_support.h"
#include "image_patch.h"
#include "tag_scenes.h"

namespace {

using namespace rtcal;
using namespace rtcal::targets;

constexpr int kWidth = 80;
constexpr int kHeight = 64;

const GreyImage& Picture() {
  static const GreyImage picture = [] {
    const camera::DigitalSensor sensor(kWidth, kHeight, 20e-6, 20e-6);
    const Rigid3d cam_from_world =
        testing::LookAt({0.0, 0.0, -0.30}, {0.0, 0.0, 0.0}, -Eigen::Vector3d::UnitY(), 0.2);
    TagRenderOptions options;
    options.supersampling = 2;
    options.noise_sigma = 0.01;
    return RenderTags(TagsOnPlane(1, 1, 0, 0.045, 0.030),
                      {camera::CollinearityModel::Ideal(8e-3), sensor, cam_from_world}, options)
        .image;
  }();
  return picture;
}

const TargetField& Field() {
  static const TargetField field = ParseTargetField(
      "rtcal_targets: 1\nname: fuzz board\nfamily: tag36h11\n"
      "tag_size: {value: 30, unit: mm}\nmeasure: corners\n"
      "coordinates: {unit: mm, handedness: right, sigma: {value: 0, unit: mm}}\n"
      "board: {columns: 1, rows: 1, first_id: 0, pitch: {value: 45, unit: mm}}\n",
      "fuzz-board.yaml");
  return field;
}

TagDetector Detector(CornerRefinement refinement) {
  TagDetectorOptions options;
  options.refinement = refinement;
  return TagDetector(options);
}

}  // namespace

void rtcal::fuzz::ReadFuzzedBytes(const std::uint8_t* data, std::size_t size) {
  GreyImage image = Picture();
  int refinement = 0;
  if (size >= 4) {
    refinement = data[3] % 3;
    fuzz::ApplyPatch(data, size, (data[3] & 4) != 0, &image);
  }
  static const TagDetector detectors[3] = {Detector(CornerRefinement::kNone),
                                           Detector(CornerRefinement::kCornerSubPix),
                                           Detector(CornerRefinement::kEdgeLines)};
  const ImageTargets found = MeasureTargets(image, Field(), detectors[refinement]);
  // The picture as rendered must show its tag (four corners), or the target fuzzes nothing: the
  // harness's failure, so not an rtcal::Error.
  if (size == 0 && found.points.size() != 4) {
    throw std::runtime_error("fuzz harness: the rendered tag is not detected");
  }
}
