# The accuracy studies in their reduced, seeded forms (the full ones: rtcal_ba study all).
rtcal_add_gtest(study monte_carlo SOURCES monte_carlo_test.cc LIBS rtcal_test_sim)
rtcal_add_gtest(study accuracy_studies SOURCES accuracy_studies_test.cc LIBS rtcal_test_sim)
