#pragma once

// Seeded random numbers that are the same on every platform: uniform and Gaussian draws made from
// std::mt19937_64's raw output (which the standard fixes exactly), not from std::*_distribution
// (whose algorithms it leaves to the library). The simulator and the test-image renderer draw
// from it, so that a seed regenerates the same project or picture anywhere.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "rtcal/core/units.h"

namespace rtcal {

// Uniform and Gaussian numbers from the engine's raw output. std::normal_distribution's
// algorithm is left to the standard library; this one is fixed, so a scenario regenerates the
// same numbers wherever mt19937_64 is mt19937_64 (it is fully specified by the standard).
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}
  // In [0, 1): the top 53 bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Box–Muller; both values of a pair are used.
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u = 1.0 - Uniform();  // (0, 1]: the logarithm stays finite
    const double v = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u));
    spare_ = radius * std::sin(2.0 * kPi * v);
    has_spare_ = true;
    return radius * std::cos(2.0 * kPi * v);
  }
  Eigen::Vector2d Gaussian2() {
    const double x = Gaussian();
    return {x, Gaussian()};
  }
  Eigen::Vector3d Gaussian3() {
    const double x = Gaussian();
    const double y = Gaussian();
    return {x, y, Gaussian()};
  }
  // In [0, n).
  std::size_t Index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(Uniform() * static_cast<double>(n)));
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rtcal
