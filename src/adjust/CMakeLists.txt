# adjust: the bundle adjustment on Ceres, with its statistics (normal equations in Schur form,
# datum and rank analysis, covariance, residual tests). cost_functions.h is header-only so that
# the tests can check its analytic Jacobians against automatic differentiation.
target_sources(rtcal PRIVATE bundle_adjustment.cc datum.cc levenberg_marquardt.cc normal_equations.cc
                             problem_builder.cc)
target_link_libraries(rtcal PRIVATE Ceres::ceres)
