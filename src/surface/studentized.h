#pragma once

// Studentised residuals for data snooping, shared by the surface fits (private header).

#include <vector>

namespace rtcal::surface {

struct StudentizedResiduals {
  std::vector<double> values;  // per point; 0 for inactive points or r_i ≈ 0
  int largest = -1;            // index of the largest |value| among active points, −1 if none
};

// Pope's externally studentised residuals t_i = e_i / (s_(i) √r_i) for weighted residuals e_i with
// redundancy numbers r_i, where s_(i)² = (Σe² − e_i²/r_i) / (redundancy − 1) is the variance
// factor without point i; t_i then follows Student's t with redundancy − 1 degrees of freedom.
StudentizedResiduals Studentize(const std::vector<double>& weighted_residuals,
                                const std::vector<double>& redundancy_numbers,
                                const std::vector<bool>& active, double weighted_square_sum,
                                int redundancy);

}  // namespace rtcal::surface
