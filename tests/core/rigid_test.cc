#include "rtcal/core/rigid.h"

#include <cmath>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace rtcal {
namespace {

Rigid3d SomeRigid(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& translation) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())), translation};
}

Eigen::Isometry3d AsIsometry(const Rigid3d& b_from_a) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = b_from_a.rotation.toRotationMatrix();
  transform.translation() = b_from_a.translation;
  return transform;
}

Eigen::Affine3d AsAffine(const Similarity3d& b_from_a) {
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  transform.linear() = b_from_a.scale * b_from_a.rotation.toRotationMatrix();
  transform.translation() = b_from_a.translation;
  return transform;
}

const Rigid3d kCFromB = SomeRigid(0.7, {1.0, -2.0, 0.5}, {0.3, -1.2, 4.0});
const Rigid3d kBFromA = SomeRigid(-2.1, {0.2, 0.4, -1.0}, {-5.0, 0.25, 1.5});
const Similarity3d kSimilarity{
    2.5,
    Eigen::Quaterniond(Eigen::AngleAxisd(1.3, Eigen::Vector3d(0.6, 0.0, 0.8))),
    {10.0, -20.0, 3.0}};
const Eigen::Vector3d kPoint(1.5, -0.75, 2.25);

TEST(Rigid3, AppliesAndComposesLikeEigenTransforms) {
  EXPECT_LT((kBFromA * kPoint - AsIsometry(kBFromA) * kPoint).norm(), 1e-14);
  const Rigid3d c_from_a = kCFromB * kBFromA;
  EXPECT_LT((c_from_a * kPoint - kCFromB * (kBFromA * kPoint)).norm(), 1e-13);
  EXPECT_LT(
      (AsIsometry(c_from_a).matrix() - (AsIsometry(kCFromB) * AsIsometry(kBFromA)).matrix()).norm(),
      1e-14);
}

TEST(Rigid3, InverseUndoesTheMotionAndKnowsTheCentre) {
  const Rigid3d a_from_b = kBFromA.Inverse();
  EXPECT_LT((a_from_b * (kBFromA * kPoint) - kPoint).norm(), 1e-14);
  const Rigid3d identity = a_from_b * kBFromA;
  EXPECT_LT(identity.translation.norm(), 1e-14);
  EXPECT_NEAR(identity.rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-14);
  EXPECT_LT((AsIsometry(a_from_b).matrix() - AsIsometry(kBFromA).inverse().matrix()).norm(), 1e-14);
  // The origin of frame b seen from frame a maps to b's origin.
  EXPECT_LT((kBFromA * kBFromA.OriginOfBInA()).norm(), 1e-14);
  const Eigen::Vector3d centre(4.0, -3.0, 100.0);
  const Rigid3d cam_from_world = Rigid3d::FromRotationAndCentre(kBFromA.rotation, centre);
  EXPECT_LT((cam_from_world.OriginOfBInA() - centre).norm(), 1e-13);
}

TEST(Similarity3, AppliesComposesAndInvertsLikeEigenTransforms) {
  EXPECT_LT((kSimilarity * kPoint - AsAffine(kSimilarity) * kPoint).norm(), 1e-13);
  const Similarity3d twice = kSimilarity * kSimilarity;
  EXPECT_NEAR(twice.scale, 6.25, 1e-15);
  EXPECT_LT((twice * kPoint - kSimilarity * (kSimilarity * kPoint)).norm(), 1e-12);
  const Similarity3d inverse = kSimilarity.Inverse();
  EXPECT_LT((inverse * (kSimilarity * kPoint) - kPoint).norm(), 1e-14);
  EXPECT_LT((AsAffine(inverse).matrix() - AsAffine(kSimilarity).inverse().matrix()).norm(), 1e-14);
  // Rigid · similarity.
  const Similarity3d mixed = kCFromB * kSimilarity;
  EXPECT_LT((mixed * kPoint - kCFromB * (kSimilarity * kPoint)).norm(), 1e-12);
  EXPECT_LT((Similarity3d::FromRigid(kBFromA) * kPoint - kBFromA * kPoint).norm(), 1e-15);
}

// A camera oriented in a model frame keeps its rotation relative to the model and its projection
// centre when the model is taken into the world; the model's scale does not enter the camera.
TEST(Similarity3, UnscaledPoseThroughASimilarityKeepsCentreAndAxes) {
  const Rigid3d cam_from_model = kCFromB;
  const Similarity3d& world_from_model = kSimilarity;
  const Rigid3d cam_from_world = (cam_from_model * world_from_model.Inverse()).Unscaled();
  EXPECT_LT(
      (cam_from_world.OriginOfBInA() - world_from_model * cam_from_model.OriginOfBInA()).norm(),
      1e-12);
  const Eigen::Quaterniond expected =
      cam_from_model.rotation * world_from_model.rotation.conjugate();
  EXPECT_NEAR(cam_from_world.rotation.angularDistance(expected), 0.0, 1e-14);
  const Rigid3d mapped = world_from_model.MapPose(cam_from_model);
  EXPECT_LT((mapped.translation - cam_from_world.translation).norm(), 1e-12);
  EXPECT_NEAR(mapped.rotation.angularDistance(cam_from_world.rotation), 0.0, 1e-14);
  // A model point and its world image project along the same camera ray.
  const Eigen::Vector3d in_cam_from_model = cam_from_model * kPoint;
  const Eigen::Vector3d in_cam_from_world = cam_from_world * (world_from_model * kPoint);
  EXPECT_LT((in_cam_from_world - world_from_model.scale * in_cam_from_model).norm(), 1e-12);
}

TEST(Rigid3, WorksWithCeresJets) {
  using Jet = ceres::Jet<double, 3>;
  // d(b_from_a · x)/dx = R, carried by the jets' derivative parts.
  const Rigid3<Jet> b_from_a = kBFromA.Cast<Jet>();
  Eigen::Matrix<Jet, 3, 1> x;
  for (int i = 0; i < 3; ++i) x[i] = Jet(kPoint[i], i);
  const Eigen::Matrix<Jet, 3, 1> y = (b_from_a.Inverse() * b_from_a) * (b_from_a * x);
  const Eigen::Matrix3d rotation = kBFromA.rotation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(y[i].a, (kBFromA * kPoint)[i], 1e-13);
    EXPECT_LT((y[i].v.transpose() - rotation.row(i)).norm(), 1e-13);
  }
  Similarity3<Jet> similarity{Jet(2.0, 0), kBFromA.rotation.cast<Jet>(),
                              kBFromA.translation.cast<Jet>()};
  const Eigen::Matrix<Jet, 3, 1> scaled = similarity.Inverse().Inverse() * kPoint.cast<Jet>();
  // d(s·R·x + t)/ds = R·x.
  const Eigen::Vector3d rotated = kBFromA.rotation * kPoint;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(scaled[i].v[0], rotated[i], 1e-13);
}

}  // namespace
}  // namespace rtcal
