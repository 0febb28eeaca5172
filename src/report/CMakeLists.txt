# The report toolkit (core and fmt only): document.cc, plot.cc, svg.cc. The error map's pictures
# need OpenCV: error_map_figure.cc. The documents: project_document.cc, project_report.cc,
# residual_plot.cc, results_json.cc (pipeline, io), surface_report.cc (io, surface).
target_sources(rtcal PRIVATE
  document.cc
  error_map_figure.cc
  plot.cc
  project_document.cc
  project_report.cc
  residual_plot.cc
  results_json.cc
  surface_report.cc
  svg.cc)
target_link_libraries(rtcal PRIVATE nlohmann_json::nlohmann_json ${OpenCV_LIBS})
