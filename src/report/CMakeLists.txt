target_sources(rtcal PRIVATE project_report.cc report_document.cc residual_plot.cc results_json.cc)
target_link_libraries(rtcal PRIVATE nlohmann_json::nlohmann_json)
