# sim: the simulator of calibration projects with known truth (scenario files, truth.json).
target_sources(rtcal PRIVATE scenario.cc simulate.cc truth_json.cc)
# Writing needs io::WriteProject (src/io/project.cc).
if(EXISTS "${PROJECT_SOURCE_DIR}/src/io/project.cc")
  target_sources(rtcal PRIVATE write_simulated_project.cc)
endif()
