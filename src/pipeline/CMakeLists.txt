# pipeline: the main job, a calibration project run stage by stage (interior orientation,
# initial orientation, bundle adjustment, surface analysis).
target_sources(rtcal PRIVATE run_project.cc)
