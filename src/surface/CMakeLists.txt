target_sources(rtcal PRIVATE
  analysis.cc
  data_snooping.cc
  error_map.cc
  iso_lines.cc
  paper_quadric.cc
  paraboloid.cc
  quadric.cc
  quadric_fit.cc
  small_solve.cc
  surface_analysis.cc
  surface_error_map.cc
  thin_plate_spline.cc)
target_link_libraries(rtcal PRIVATE Ceres::ceres)
