#include "studentized.h"

#include <cmath>

namespace rtcal::surface {

StudentizedResiduals Studentize(const std::vector<double>& weighted_residuals,
                                const std::vector<double>& redundancy_numbers,
                                const std::vector<bool>& active, double weighted_square_sum,
                                int redundancy) {
  StudentizedResiduals out;
  out.values.assign(weighted_residuals.size(), 0.0);
  if (redundancy < 2) return out;
  double largest = -1;
  for (size_t i = 0; i < weighted_residuals.size(); ++i) {
    const double r = redundancy_numbers[i];
    // A point with (almost) no redundancy controls itself: its residual says nothing.
    if (!active[i] || r < 1e-6) continue;
    const double e = weighted_residuals[i];
    const double without = (weighted_square_sum - e * e / r) / (redundancy - 1);
    if (!(without > 0)) continue;
    out.values[i] = e / std::sqrt(without * r);
    if (std::abs(out.values[i]) > largest) {
      largest = std::abs(out.values[i]);
      out.largest = static_cast<int>(i);
    }
  }
  return out;
}

}  // namespace rtcal::surface
