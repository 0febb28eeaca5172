#pragma once

// A simulated photogrammetric network with known truth, for the bundle-adjustment tests and
// benchmarks: targets on a paraboloid reflector, convergent camera stations around and above it
// (alternately rolled by 90° so that self-calibration is well determined), a full-frame camera
// with distortion, Gaussian image noise and perturbed start values.

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/adjust/network.h"

namespace rtcal::test {

struct NetworkSpec {
  int images = 12;
  int targets = 80;
  double diameter_m = 12.0;       ///< Of the reflector; focal length 0.4 × diameter.
  double distance_m = 16.0;       ///< Camera stations from the reflector's vertex.
  double image_sigma_m = 0.5e-6;  ///< Per image coordinate (0.1 px of a 5 µm sensor).
  bool self_calibration = false;  ///< Free c, x0, y0, K1, K2, K3, P1, P2.
  /// Rim points given as control (0: none), with this sigma per axis (0: fixed).
  int control_points = 4;
  double control_sigma_m = 0.0;
  double start_position_error_m = 0.05;  ///< Perturbation of the start centres and points.
  double start_angle_error_rad = 0.01;   ///< Of the start rotations.
  unsigned seed = 1;
};

struct SimulatedNetwork {
  adjust::Network network;  ///< Noisy observations, perturbed start values.
  adjust::Network truth;    ///< The same network at the true values (no noise in its values).
  std::vector<Eigen::Vector3d> true_points;  ///< Parallel to network.points.
};

/// The camera: 24 mm on a 36 × 24 mm sensor with moderate barrel and decentring distortion.
camera::CollinearityModel SimulatedCamera();

/// Builds the network; noise from `spec.seed` unless a generator is passed.
SimulatedNetwork SimulateConvergentNetwork(const NetworkSpec& spec);
SimulatedNetwork SimulateConvergentNetwork(const NetworkSpec& spec, std::mt19937_64& random);

/// Draws new image noise on the truth's image points (same geometry, new trial).
void RedrawImageNoise(const SimulatedNetwork& simulated, double sigma_m, std::mt19937_64& random,
                      adjust::Network* network);

/// Keeps each point's observations in `rays` neighbouring images of the ring only (a different
/// run of images per point), so that the reduced camera system is sparse — a strip's structure
/// on the ring's geometry (the control stays).
void KeepNeighbouringRays(int rays, SimulatedNetwork* simulated);

/// The network with one more image, `id`, at the pose of the first one, seeing only the targets
/// T0 and T1 (noise-free): two of its six orientation parameters stay free whatever the control,
/// a rank defect that is no datum motion.
adjust::Network WithImageSeeingTwoPoints(const SimulatedNetwork& simulated, const std::string& id);

}  // namespace rtcal::test
