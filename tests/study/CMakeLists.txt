# The accuracy studies in their reduced, seeded forms (the full ones: rtcal_ba study all).
rtcal_add_gtest(study monte_carlo SOURCES monte_carlo_test.cc ../sim/sim_test_util.cc)
rtcal_add_gtest(study accuracy_studies SOURCES accuracy_studies_test.cc ../sim/sim_test_util.cc)
