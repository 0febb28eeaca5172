#include "small_solve.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "rtcal/core/dependency_logging.h"
#include "rtcal/core/error.h"

namespace rtcal::surface::internal {

int SolveSmallProblem(ceres::Problem& problem, const std::string& what) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  QuietDependencyLogging();
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    throw SolveError(fmt::format("{} failed: {}", what, summary.message));
  }
  return static_cast<int>(summary.iterations.size());
}

}  // namespace rtcal::surface::internal
