# study: Monte Carlo accuracy studies of the main job (simulate → run → compare with the truth),
# their tables and plots.
target_sources(rtcal PRIVATE monte_carlo.cc accuracy_studies.cc study_report.cc)
