rtcal_add_gtest(pipeline run_project
  SOURCES run_project_test.cc LIBS rtcal_test_network fmt::fmt)
# Numbers mean the same under a comma-decimal global locale (de_DE.UTF-8, made by setup-debian.sh).
rtcal_add_gtest(pipeline locale SOURCES locale_test.cc)
