target_sources(rtcal PRIVATE bal_file.cc bal_network.cc points_file.cc project.cc project_tables.cc surface_fields.cc text_table.cc surface_job.cc surface_results.cc yaml_field.cc yaml_writer.cc)
target_link_libraries(rtcal PRIVATE yaml-cpp nlohmann_json::nlohmann_json BZip2::BZip2)
