#pragma once

// A photogrammetric survey of a 12 m reflector, with its truth, for the dot detector's tests and
// benchmark and for end-to-end tests of the automatic measurement.
//
// The scene (world frame: right-handed metres, vertex at the origin, axis +z, concave side up):
//   - the paraboloid x² + y² = 4 f z, D = 12 m, f = 4.8 m (f/D = 0.4), rim 1.875 m above the
//     vertex;
//   - about 2,000 retro-reflective dots tangent to it on rings 0.23 m apart (normal: the inward,
//     upward normal), their diameter chosen so that they image at about 8 px at the median
//     distance (6 … 12 px over the survey);
//   - 40 coded targets, tag36h11 ids 0 … 39, tangent to it on three rings (TagsOnParaboloid),
//     with no dot within 0.3 m of one;
//   - four feed legs (struts, 0.05 m radius) from the rim at 45°, 135°, 225° and 315° to the
//     focus (0, 0, f);
//   - 48 convergent camera poses above and around the dish (three rings of heights 11 … 14 m,
//     looking at points across the axis from them) with rolls of 0°, ±90° and 180° and a few
//     degrees more;
//   - a 36 × 24 mm digital camera, c = 20 mm, slight radial distortion, its pixel count a
//     parameter (the tests use about 6 MP, the benchmark 45 MP).
// An image: the tags first (RenderTags without degradation: dark background, bright tag
// whites as retro-reflective tags look in flash light), the dots and struts over it (DrawDots:
// brightness falling with distance, incidence and off the flash's axis, exposure set so that
// the nearest dot seen square on reaches 0.85), then DegradeImage (blur 0.7 px, 1 % noise, 8 bits).
//
//     const DishSurvey survey = MakeDishSurvey({3000, 2000});
//     const DishImage view = RenderDishImage(survey, 7);
//     view.image; view.dots[i].centre_px; survey.dots[i].centre_in_world;

#include <cstdint>
#include <vector>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/rigid.h"
#include "rtcal/targets/dot_renderer.h"
#include "rtcal/targets/grey_image.h"
#include "rtcal/targets/tag_renderer.h"

namespace rtcal::targets::testing {

struct DishSurveyOptions {
  int width_px = 3000;  ///< Of the 36 × 24 mm sensor (the pitch follows).
  int height_px = 2000;
  /// The dots' diameter, m; 0: chosen so that they image at `dot_image_px` at the median
  /// camera-to-dot distance.
  double dot_diameter_m = 0.0;
  double dot_image_px = 7.5;
  double tag_size_m = 0.2;  ///< Edge of the tags' black square.
};

struct DishSurvey {
  double diameter_m = 12.0;
  double focal_length_m = 4.8;
  std::vector<SceneDot> dots;      ///< Centre, normal and diameter of each, world frame.
  std::vector<SceneTag> tags;      ///< Ids 0 … 39.
  std::vector<SceneStrut> struts;  ///< The four feed legs.
  camera::CollinearityModel model;
  camera::DigitalSensor sensor{1, 1, 1.0, 1.0};
  std::vector<Rigid3d> cam_from_world;  ///< The survey's poses.
};

DishSurvey MakeDishSurvey(const DishSurveyOptions& options = {});

struct DishImageOptions {
  double blur_sigma_px = 0.7;
  double noise_sigma = 0.01;
  int bit_depth = 8;
  int dot_supersampling = 8;
  int tag_supersampling = 3;  ///< The tags' corners are not what these images test.
  int clutter_count = 0;
  double beam_exponent = 4.0;  ///< The flash's fall-off (DotRenderOptions).
  std::uint64_t seed = 1;      ///< Of the noise and the clutter, plus the image's index.
};

struct DishImage {
  GreyImage image;
  std::vector<DotTruth> dots;  ///< One per survey dot, in order.
  std::vector<TagTruth> tags;  ///< One per survey tag, in order.
  Rigid3d cam_from_world;
};

/// Image `index` (0 … cam_from_world.size() − 1) of the survey.
DishImage RenderDishImage(const DishSurvey& survey, int index,
                          const DishImageOptions& options = {});

}  // namespace rtcal::targets::testing
