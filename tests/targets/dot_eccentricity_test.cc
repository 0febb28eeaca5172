// The eccentricity of a circular target's image (dot_detector.h) against the closed form for a
// distortion-free camera: the circle's image is the conic H⁻ᵀ·diag(1, 1, −r²)·H⁻¹, H the
// homography from the circle's plane to the image, and its centre −A⁻¹b. EccentricityOffsetPx
// computes it another way (the boundary projected and an ellipse fitted), so the two agree only
// if both are right.

#include <gtest/gtest.h>

#include "rtcal/core/error.h"
#include "rtcal/targets/dot_detector.h"

#include "tag_scenes.h"

namespace rtcal::targets {
namespace {

using Model = camera::CollinearityModel;

// A distortion-free camera: image coordinates are an affine function of (X/Z, Y/Z), which keeps
// a conic's centre a conic's centre.
Model PinholeModel() { return Model({8.0e-3, 0.03e-3, -0.02e-3, 0, 0, 0, 0, 0, 0, 0}); }

// The closed form, in the camera's normalised plane, mapped to pixels through the model.
Eigen::Vector2d ConicCentreOffsetPx(const Model& model, const camera::DigitalSensor& sensor,
                                    const Rigid3d& cam_from_world, const Eigen::Vector3d& centre,
                                    const Eigen::Vector3d& normal, double diameter) {
  const Eigen::Matrix3d rotation = cam_from_world.rotation.toRotationMatrix();
  const Eigen::Vector3d u = rotation * normal.unitOrthogonal();
  const Eigen::Vector3d v = rotation * normal.cross(normal.unitOrthogonal());
  Eigen::Matrix3d h;
  h << u, v, cam_from_world * centre;
  const double r = 0.5 * diameter;
  const Eigen::Matrix3d circle = Eigen::Vector3d(1, 1, -r * r).asDiagonal();
  const Eigen::Matrix3d h_inverse = h.inverse();
  const Eigen::Matrix3d conic = h_inverse.transpose() * circle * h_inverse;
  const Eigen::Vector2d ellipse_centre =
      -conic.topLeftCorner<2, 2>().inverse() * conic.topRightCorner<2, 1>();
  const auto pixel = [&](const Eigen::Vector2d& normalised) {
    return sensor.PixelFromImage(*model.ImageFromCam(normalised.homogeneous()));
  };
  const Eigen::Vector3d c_cam = cam_from_world * centre;
  return pixel(ellipse_centre) - pixel(c_cam.hnormalized());
}

struct Case {
  Eigen::Vector3d camera_centre;
  Eigen::Vector3d dot_centre;
  Eigen::Vector3d normal;
  double diameter;
};

TEST(DotEccentricity, AgreesWithTheClosedFormOfTheImagedConic) {
  const auto sensor = testing::TestSensor();
  const Model model = PinholeModel();
  const std::vector<Case> cases = {
      // Square on at the image centre: no eccentricity.
      {{0, 0, -1.0}, {0, 0, 0}, {0, 0, -1}, 0.02},
      // Square on but off the axis, then tilted by 30°, 60° and 75°, large and small dots.
      {{0.3, 0.2, -1.0}, {0, 0, 0}, {0, 0, -1}, 0.02},
      {{0.5, 0, -0.9}, {0, 0, 0}, {0, -0.5, -std::sqrt(0.75)}, 0.05},
      {{0.1, -0.2, -0.8}, {0.02, 0.01, 0}, Eigen::Vector3d(0.7, 0.3, -0.4).normalized(), 0.03},
      {{-0.4, 0.3, -0.5}, {0, 0, 0}, Eigen::Vector3d(0.9, 0.1, -0.25).normalized(), 0.01},
  };
  double largest = 0.0;
  for (const Case& c : cases) {
    const Rigid3d cam_from_world =
        testing::LookAt(c.camera_centre, c.dot_centre + Eigen::Vector3d(0.05, -0.03, 0),
                        Eigen::Vector3d::UnitY(), 0.3);
    const Eigen::Vector2d expected =
        ConicCentreOffsetPx(model, sensor, cam_from_world, c.dot_centre, c.normal, c.diameter);
    const Eigen::Vector2d offset =
        EccentricityOffsetPx(model, sensor, cam_from_world, c.dot_centre, c.normal, c.diameter);
    // OpenCV's ellipse comes back in single precision: agreement to 1e-4 px, three orders below
    // what a detector resolves.
    EXPECT_LT((offset - expected).norm(), 1e-4)
        << offset.transpose() << " vs " << expected.transpose();
    largest = std::max(largest, expected.norm());
  }
  // The cases are not all trivial: a tilted, large dot is off by a visible fraction of a pixel.
  EXPECT_GT(largest, 0.05);
}

TEST(DotEccentricity, GrowsWithTheDotsSizeAsItsSquare) {
  // For small dots the offset is second order in the radius (a first-order offset would be an
  // error of the construction).
  const auto sensor = testing::TestSensor();
  const Model model = testing::TestModel();
  const Rigid3d cam_from_world =
      testing::LookAt({0.4, 0.1, -0.6}, {0, 0, 0}, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d normal = Eigen::Vector3d(0.5, 0.2, -0.8).normalized();
  const double small = EccentricityOffsetPx(model, sensor, cam_from_world, {}, normal, 0.01).norm();
  const double large = EccentricityOffsetPx(model, sensor, cam_from_world, {}, normal, 0.02).norm();
  EXPECT_NEAR(large / small, 4.0, 0.05);
}

TEST(DotEccentricity, RefusesDotsBehindTheCameraOrSeenEdgeOn) {
  const auto sensor = testing::TestSensor();
  const Model model = testing::TestModel();
  const Rigid3d cam_from_world = testing::LookAt({0, 0, -1}, {0, 0, 0}, Eigen::Vector3d::UnitY());
  EXPECT_THROW(EccentricityOffsetPx(model, sensor, cam_from_world, {0, 0, -2}, {0, 0, 1}, 0.02),
               GeometryError);
  EXPECT_THROW(EccentricityOffsetPx(model, sensor, cam_from_world, {0, 0, 0}, {1, 0, 0}, 0.02),
               GeometryError);
  EXPECT_THROW(EccentricityOffsetPx(model, sensor, cam_from_world, {0, 0, 0}, {0, 0, 2}, 0.02),
               InvalidArgumentError);
  EXPECT_THROW(EccentricityOffsetPx(model, sensor, cam_from_world, {0, 0, 0}, {0, 0, -1}, 0.0),
               InvalidArgumentError);
}

}  // namespace
}  // namespace rtcal::targets
