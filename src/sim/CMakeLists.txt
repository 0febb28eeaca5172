# sim: the simulator of calibration projects with known truth (scenario files, truth.json).
target_sources(rtcal PRIVATE scenario.cc simulate.cc truth_json.cc write_simulated_project.cc)
