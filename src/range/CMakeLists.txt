# range: time-synchronised multi-station triangulation of moving targets in a geodetic frame
# (stations, intersection, Kalman/RTS smoothing, evaluation of other instruments), the range file
# and report, and the simulated range.
target_sources(rtcal PRIVATE station_model.cc intersect.cc smoother.cc evaluation.cc
                             range_session.cc range_file.cc range_run.cc range_report.cc
                             range_simulation.cc range_scenario_file.cc)
