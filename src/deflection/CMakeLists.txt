# deflection: epochs of a model under load — per-epoch adjustment on the control grid, displacements
# with their tests, congruence of the control, plug heights, dynamic series, report, simulation.
target_sources(rtcal PRIVATE congruence.cc deflection_analysis.cc deflection_report.cc
               epoch_set.cc free_network.cc wing_scenario.cc wing_simulation.cc)
