// The covariance computed through the reduced (Schur-complement) system against
// ceres::Covariance on the same problem with a fixed datum: both must give the same numbers.

#include <map>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include "rtcal/adjust/bundle_adjustment.h"

#include "adjust/cost_functions.h"
#include "simulated_network.h"

namespace rtcal::adjust {
namespace {

/// The adjusted network as an independent Ceres problem built from the observation equations,
/// with its parameter values at the adjustment's solution.
struct CeresReference {
  std::vector<std::array<double, internal::kPoseSize>> poses;  // quaternion x, y, z, w; centre
  std::array<double, camera::CollinearityModel::kNumParameters> intrinsics{};
  std::vector<std::array<double, 3>> points;
  ceres::Problem problem;

  CeresReference(const Network& network, const AdjustmentResult& result) {
    poses.resize(network.images.size());
    points.resize(network.points.size());
    for (std::size_t i = 0; i < network.images.size(); ++i) {
      const Eigen::Quaterniond q = result.images[i].cam_from_world.rotation;
      const Eigen::Vector3d c = result.images[i].centre_in_world();
      poses[i] = {q.x(), q.y(), q.z(), q.w(), c.x(), c.y(), c.z()};
    }
    intrinsics = result.cameras[0].model.parameters();
    std::map<std::string, std::size_t> point_index;
    for (std::size_t p = 0; p < network.points.size(); ++p) {
      const Eigen::Vector3d& x = result.points[p].point_in_world;
      points[p] = {x.x(), x.y(), x.z()};
      point_index[network.points[p].id] = p;
    }
    std::map<std::string, std::size_t> image_index;
    for (std::size_t i = 0; i < network.images.size(); ++i) image_index[network.images[i].id] = i;
    for (const ImagePointObservation& o : network.image_points) {
      const std::size_t i = image_index.at(o.image_id);
      problem.AddResidualBlock(
          new internal::ImagePointCost(o.point_in_image_m, o.sigma_m), nullptr,
          {poses[i].data(), intrinsics.data(), points[point_index.at(o.point_id)].data()});
    }
    for (auto& pose : poses) {
      problem.SetManifold(
          pose.data(),
          new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>);
    }
    std::vector<int> held;
    for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
      const auto& free = network.cameras[0].free_parameters;
      if (std::find(free.begin(), free.end(), k) == free.end()) held.push_back(k);
    }
    problem.SetManifold(intrinsics.data(),
                        new ceres::SubsetManifold(camera::CollinearityModel::kNumParameters, held));
    for (const ControlPoint& control : network.control) {
      problem.SetParameterBlockConstant(points[point_index.at(control.point_id)].data());
    }
  }
};

double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// `rays` > 0 keeps each point's observations in that many images only (a different set per point):
// each point is then connected to few of the reduced blocks, and its covariance is computed block
// by block; seen by every image, points are batched into one product with Q_cc.
void ExpectEqualsCeresCovariance(int rays) {
  test::NetworkSpec spec;
  spec.images = 10;
  spec.targets = 60;
  spec.self_calibration = true;
  test::SimulatedNetwork simulated = test::SimulateConvergentNetwork(spec);
  if (rays > 0) {
    std::map<std::string, int> point_number, image_number;
    for (const auto& p : simulated.network.points)
      point_number.emplace(p.id, static_cast<int>(point_number.size()));
    for (const auto& i : simulated.network.images)
      image_number.emplace(i.id, static_cast<int>(image_number.size()));
    std::vector<ImagePointObservation> kept;
    for (const ImagePointObservation& o : simulated.network.image_points) {
      const int offset =
          (image_number.at(o.image_id) - point_number.at(o.point_id) % spec.images + spec.images) %
          spec.images;
      if (offset < rays) kept.push_back(o);
    }
    ASSERT_LT(kept.size(), simulated.network.image_points.size() / 2);
    simulated.network.image_points = kept;
  }
  // K2 and K3 stay fixed here: their Jacobian columns are 10⁻⁸ of the others', below the rank
  // threshold of SuiteSparseQR on the unscaled Jacobian that ceres::Covariance factorises
  // (rtcal's own rank test is Jacobi-scaled and keeps them).
  using Parameter = camera::CollinearityModel::Parameter;
  simulated.network.cameras[0].free_parameters = {Parameter::kC,  Parameter::kX0, Parameter::kY0,
                                                  Parameter::kK1, Parameter::kP1, Parameter::kP2};
  const AdjustmentResult result = AdjustBundle(simulated.network);
  ASSERT_TRUE(result.solver.converged);

  CeresReference reference(simulated.network, result);
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t p = 0; p < static_cast<std::size_t>(spec.targets); ++p) {
    blocks.emplace_back(reference.points[p].data(), reference.points[p].data());
  }
  for (const auto& pose : reference.poses) blocks.emplace_back(pose.data(), pose.data());
  blocks.emplace_back(reference.intrinsics.data(), reference.intrinsics.data());
  ASSERT_TRUE(covariance.Compute(blocks, &reference.problem));

  for (std::size_t p = 0; p < static_cast<std::size_t>(spec.targets); ++p) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> expected;
    covariance.GetCovarianceBlock(reference.points[p].data(), reference.points[p].data(),
                                  expected.data());
    EXPECT_LT(RelativeDifference(result.points[p].covariance, expected), 1e-8) << "point " << p;
  }
  for (std::size_t i = 0; i < reference.poses.size(); ++i) {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> expected;
    covariance.GetCovarianceBlockInTangentSpace(reference.poses[i].data(),
                                                reference.poses[i].data(), expected.data());
    // rtcal reports rotation angles; Ceres' quaternion tangent is half the rotation vector.
    expected.topRows<3>() *= 2.0;
    expected.leftCols<3>() *= 2.0;
    EXPECT_LT(RelativeDifference(result.images[i].covariance, expected), 1e-8) << "image " << i;
  }
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> intrinsics;
  covariance.GetCovarianceBlockInTangentSpace(reference.intrinsics.data(),
                                              reference.intrinsics.data(), intrinsics.data());
  // Both in ascending parameter order (the simulated free set is listed in that order).
  EXPECT_LT(RelativeDifference(result.cameras[0].covariance, intrinsics), 1e-8);
  const Eigen::MatrixXd correlation = result.cameras[0].Correlation();
  EXPECT_NEAR(correlation(0, 0), 1.0, 1e-12);
  EXPECT_LE(correlation.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  // The redundancy numbers (from J Q Jᵀ, image–point cross covariances included) sum to the
  // redundancy: trace(I − J N⁻¹ Jᵀ P) = n − u.
  double redundancy_numbers = 0;
  for (const auto& r : result.residuals) redundancy_numbers += r.redundancy;
  EXPECT_NEAR(redundancy_numbers, result.statistics.redundancy,
              1e-6 * result.statistics.redundancy);
}

TEST(SchurCovariance, EqualsCeresCovarianceOnAFixedDatumNetwork) { ExpectEqualsCeresCovariance(0); }

TEST(SchurCovariance, EqualsCeresCovarianceWhenPointsSeeFewImages) {
  ExpectEqualsCeresCovariance(4);
}

}  // namespace
}  // namespace rtcal::adjust
