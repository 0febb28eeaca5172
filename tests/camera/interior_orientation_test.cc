#include "rtcal/camera/interior_orientation.h"

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"

namespace rtcal::camera {
namespace {

using ::testing::HasSubstr;

// Eight fiducials of a 230 × 230 mm aerial-style plate: corners and mid-sides, image frame.
std::vector<Fiducial> EightFiducials() {
  std::vector<Fiducial> fiducials;
  int id = 1;
  for (const double x : {-0.106, 0.0, 0.106}) {
    for (const double y : {-0.106, 0.0, 0.106}) {
      if (x == 0.0 && y == 0.0) continue;
      fiducials.push_back({std::to_string(id++), Eigen::Vector2d(x, y)});
    }
  }
  return fiducials;
}

// A plate laid on a comparator: shifted, rotated by 0.7°, stretched 3e-4 in x and −2e-4 in y,
// sheared by 1.5e-4 (film or glass deformation and comparator axes).
Eigen::Matrix3d TrueComparatorFromImage() {
  Eigen::Matrix3d deformation = Eigen::Matrix3d::Identity();
  deformation.topLeftCorner<2, 2>() << 1.0003, 1.5e-4, 0.0, 0.9998;
  Eigen::Matrix3d motion = Eigen::Matrix3d::Identity();
  motion.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(0.7 * kDegree).toRotationMatrix();
  motion.topRightCorner<2, 1>() << 0.1203, 0.1187;
  return motion * deformation;
}

std::vector<FiducialObservation> Measure(const std::vector<Fiducial>& fiducials,
                                         const Eigen::Matrix3d& comparator_from_image,
                                         double sigma_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<FiducialObservation> measured;
  for (const auto& fiducial : fiducials) {
    const Eigen::Vector2d exact =
        (comparator_from_image * fiducial.point_in_image.homogeneous()).hnormalized();
    measured.push_back({fiducial.id, exact + Eigen::Vector2d(noise(rng), noise(rng))});
  }
  return measured;
}

TEST(InteriorOrientation, RecoversAnAffinePlateDeformationFromNoisyFiducials) {
  constexpr double kSigmaM = 2e-6;  // a comparator reading to about 2 µm
  std::mt19937 rng(19590314);
  const std::vector<Fiducial> fiducials = EightFiducials();
  const Eigen::Matrix3d comparator_from_image = TrueComparatorFromImage();
  InteriorOrientationOptions options;
  options.transform = FiducialTransform::kAffine;

  const InteriorOrientation io = InteriorOrientation::Fit(
      fiducials, Measure(fiducials, comparator_from_image, kSigmaM, rng), options);
  EXPECT_EQ(io.transform(), FiducialTransform::kAffine);
  EXPECT_EQ(io.redundancy(), 2 * 8 - 6);
  // The fitted transformation maps the whole format to within a few σ of the truth (the
  // propagated standard error of the fit is below σ inside the fiducial frame).
  double worst = 0.0;
  for (double x = -0.115; x <= 0.115; x += 0.023) {
    for (double y = -0.115; y <= 0.115; y += 0.023) {
      const Eigen::Vector2d image(x, y);
      const Eigen::Vector2d comparator =
          (comparator_from_image * image.homogeneous()).hnormalized();
      worst = std::max(worst, (io.ImageFromComparator(comparator) - image).norm());
    }
  }
  EXPECT_LT(worst, 4 * kSigmaM);
  std::cout << "[ measured ] affine IO: max format error " << worst / kMicrometre
            << " um for sigma " << kSigmaM / kMicrometre << " um; rms " << io.rms_m() / kMicrometre
            << " um, sigma0 " << *io.sigma0_m() / kMicrometre << " um\n";

  // Over many plates the residuals are as large as the noise says: E[Σr²] = (2n − u)·σ², so the
  // mean of sigma0² estimates σ². Its standard error over 400 plates with 10 redundant
  // coordinates each is sqrt(2 / (10 · 400)) ≈ 2.2 %; allow 4 standard errors.
  double sum_sigma0_sq = 0.0;
  double sum_rms_sq = 0.0;
  constexpr int kPlates = 400;
  for (int plate = 0; plate < kPlates; ++plate) {
    const InteriorOrientation trial = InteriorOrientation::Fit(
        fiducials, Measure(fiducials, comparator_from_image, kSigmaM, rng), options);
    sum_sigma0_sq += std::pow(*trial.sigma0_m(), 2);
    sum_rms_sq += std::pow(trial.rms_m(), 2);
  }
  const double sigma0_ratio = sum_sigma0_sq / kPlates / (kSigmaM * kSigmaM);
  EXPECT_NEAR(sigma0_ratio, 1.0, 4 * std::sqrt(2.0 / (10 * kPlates)));
  // rms² = Σ|r|² / n, so its mean is (2n − u)/n · σ² = 10/8 σ².
  EXPECT_NEAR(sum_rms_sq / kPlates / (kSigmaM * kSigmaM), 10.0 / 8.0,
              10.0 / 8.0 * 4 * std::sqrt(2.0 / (10 * kPlates)));
  std::cout << "[ measured ] affine IO over " << kPlates
            << " plates: mean sigma0^2 / sigma^2 = " << sigma0_ratio << '\n';
}

TEST(InteriorOrientation, ProjectiveRecoversATiltedPlateExactly) {
  Eigen::Matrix3d comparator_from_image = TrueComparatorFromImage();
  comparator_from_image(2, 0) = 0.02;  // 1/m: a slight tilt of the plate on the comparator
  comparator_from_image(2, 1) = -0.015;
  std::mt19937 rng(1);
  const std::vector<Fiducial> fiducials = EightFiducials();
  const InteriorOrientation io =
      InteriorOrientation::Fit(fiducials, Measure(fiducials, comparator_from_image, 0.0, rng));
  EXPECT_EQ(io.transform(), FiducialTransform::kProjective);  // chosen for 8 fiducials
  EXPECT_LT(io.rms_m(), 1e-12);
  const Eigen::Vector2d image(0.05, -0.08);
  const Eigen::Vector2d comparator = (comparator_from_image * image.homogeneous()).hnormalized();
  EXPECT_LT((io.ImageFromComparator(comparator) - image).norm(), 1e-12);
  EXPECT_LT((io.ComparatorFromImage(image) - comparator).norm(), 1e-12);
}

TEST(InteriorOrientation, ChoosesTheTransformationByTheNumberOfFiducials) {
  EXPECT_THROW(ChooseFiducialTransform(1), GeometryError);
  const std::vector<Fiducial> all = EightFiducials();
  std::mt19937 rng(7);
  const Eigen::Matrix3d comparator_from_image = TrueComparatorFromImage();
  for (int n = 2; n <= 8; ++n) {
    const std::vector<Fiducial> some(all.begin(), all.begin() + n);
    const FiducialTransform expected = ChooseFiducialTransform(n);
    const InteriorOrientation io =
        InteriorOrientation::Fit(some, Measure(some, comparator_from_image, 1e-6, rng));
    EXPECT_EQ(io.transform(), expected) << n;
    EXPECT_EQ(io.redundancy(), 2 * n - FiducialTransformParameterCount(expected)) << n;
    // At least two redundant coordinates, except for the exactly determined pair.
    EXPECT_GE(io.redundancy(), n == 2 ? 0 : 2) << n;
    EXPECT_EQ(io.sigma0_m().has_value(), io.redundancy() > 0) << n;
  }
}

TEST(InteriorOrientation, TooFewFiducialsIsAGeometryError) {
  const std::vector<Fiducial> fiducials = EightFiducials();
  const std::vector<FiducialObservation> one = {{"1", Eigen::Vector2d(0.01, 0.02)}};
  EXPECT_THROW(InteriorOrientation::Fit(fiducials, one), GeometryError);
  const std::vector<FiducialObservation> two = {{"1", Eigen::Vector2d(0.01, 0.02)},
                                                {"2", Eigen::Vector2d(0.01, 0.12)}};
  InteriorOrientationOptions affine;
  affine.transform = FiducialTransform::kAffine;
  try {
    InteriorOrientation::Fit(fiducials, two, affine);
    FAIL() << "affine from 2 fiducials";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("affine transformation needs at least 3"));
  }
  // Three collinear marks (1, 2, 3 share x = −106 mm) leave the affine fit undetermined.
  std::mt19937 rng(3);
  const std::vector<Fiducial> column(fiducials.begin(), fiducials.begin() + 3);
  EXPECT_THROW(InteriorOrientation::Fit(
                   fiducials, Measure(column, TrueComparatorFromImage(), 0.0, rng), affine),
               GeometryError);
}

TEST(InteriorOrientation, AResidualOverTheToleranceNamesTheFiducial) {
  std::mt19937 rng(11);
  const std::vector<Fiducial> fiducials = EightFiducials();
  std::vector<FiducialObservation> measured =
      Measure(fiducials, TrueComparatorFromImage(), 1e-6, rng);
  InteriorOrientationOptions options;
  options.tolerance_m = 15e-6;
  options.tolerance_source = "calib/cameras/test.yaml";
  options.measurement_source = "plates/001.csv";
  EXPECT_NO_THROW(InteriorOrientation::Fit(fiducials, measured, options));
  measured[4].point_in_comparator.x() += 80e-6;  // a misread mark
  try {
    InteriorOrientation::Fit(fiducials, measured, options);
    FAIL() << "80 µm blunder accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "fiducial " + measured[4].id);
    EXPECT_EQ(e.location().file, "plates/001.csv");
    EXPECT_THAT(e.what(), HasSubstr("exceeds the tolerance 0.0150 mm"));
    EXPECT_THAT(e.what(), HasSubstr("calib/cameras/test.yaml"));
  }
}

TEST(InteriorOrientation, RejectsUnknownAndRepeatedIds) {
  const std::vector<Fiducial> fiducials = EightFiducials();
  const std::vector<FiducialObservation> unknown = {{"1", Eigen::Vector2d(0, 0)},
                                                    {"X", Eigen::Vector2d(1, 0)}};
  EXPECT_THROW(InteriorOrientation::Fit(fiducials, unknown), InvalidArgumentError);
  const std::vector<FiducialObservation> twice = {{"1", Eigen::Vector2d(0, 0)},
                                                  {"1", Eigen::Vector2d(1, 0)}};
  EXPECT_THROW(InteriorOrientation::Fit(fiducials, twice), InvalidArgumentError);
}

TEST(InteriorOrientation, WorksWithTheWildP30FiducialsAndTolerance) {
  const CameraCalibration p30 =
      LoadCameraCalibration(std::string(RTCAL_SOURCE_DIR) + "/calib/cameras/wild-p30.yaml");
  ASSERT_TRUE(p30.plate.has_value());
  std::mt19937 rng(1959);
  const InteriorOrientation io = InteriorOrientation::Fit(
      p30.plate->fiducials, Measure(p30.plate->fiducials, TrueComparatorFromImage(), 2e-6, rng),
      p30.FiducialOptions());
  EXPECT_EQ(io.transform(), FiducialTransform::kAffine);  // four marks
  EXPECT_LT(io.rms_m(), p30.plate->fiducial_tolerance_m);

  // A plate measurement, comparator → image frame → ray → image frame → comparator, closes to
  // rounding (the round-trip bound of the camera suite, 1e-10 mm).
  for (const Eigen::Vector2d& point_in_image :
       {Eigen::Vector2d(0.0683, 0.0442), Eigen::Vector2d(-0.0683, -0.0442),
        Eigen::Vector2d(0.01, -0.03)}) {
    const Eigen::Vector2d comparator = io.ComparatorFromImage(point_in_image);
    const RayResult ray = p30.model.CamFromImage(io.ImageFromComparator(comparator));
    ASSERT_TRUE(ray.ok());
    const Eigen::Vector2d back = io.ComparatorFromImage(*p30.model.ImageFromCam(ray.ray_in_cam));
    EXPECT_LT((back - comparator).norm(), 1e-10 * kMillimetre);
  }
}

}  // namespace
}  // namespace rtcal::camera
