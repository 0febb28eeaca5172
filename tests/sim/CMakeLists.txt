rtcal_add_gtest(sim scenario SOURCES scenario_test.cc)
rtcal_add_gtest(sim simulate SOURCES simulate_test.cc sim_test_util.cc)
# Needs io::WriteProject (src/io/project.cc).
if(EXISTS "${PROJECT_SOURCE_DIR}/src/io/project.cc")
  rtcal_add_gtest(sim ohio40 SOURCES ohio40_test.cc)
endif()
