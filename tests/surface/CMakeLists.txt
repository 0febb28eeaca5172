rtcal_add_gtest(surface paper_quadric SOURCES paper_quadric_test.cc)
rtcal_add_gtest(surface ockert SOURCES ockert_surface_test.cc)
rtcal_add_gtest(surface quadric_fit SOURCES quadric_fit_test.cc)
rtcal_add_gtest(surface error_map SOURCES error_map_test.cc)
rtcal_add_gtest(surface analysis SOURCES analysis_test.cc)
rtcal_add_gtest(surface feed SOURCES feed_test.cc)
# These include the private surface/paraboloid_model.h and surface/quadric_distance.h, to check
# the fits' analytic derivatives against Ceres' automatic differentiation.
rtcal_add_gtest(surface paraboloid SOURCES paraboloid_test.cc LIBS Ceres::ceres)
rtcal_add_gtest(surface model SOURCES surface_model_test.cc LIBS Ceres::ceres)
foreach(target test_surface_paraboloid test_surface_model)
  target_include_directories(${target} PRIVATE "${RTCAL_STAGE_DIR}/private/surface")
endforeach()
rtcal_add_gtest(surface elevation_series SOURCES elevation_series_test.cc)
rtcal_add_gtest(surface panels SOURCES panels_test.cc LIBS fmt::fmt)
# box_grid_test includes the private src/surface/box_grid.h and compiles its source: the library
# does not export it.
rtcal_add_gtest(surface box_grid
  SOURCES box_grid_test.cc "${PROJECT_SOURCE_DIR}/src/surface/box_grid.cc")
target_include_directories(test_surface_box_grid PRIVATE "${RTCAL_STAGE_DIR}/private/surface")
