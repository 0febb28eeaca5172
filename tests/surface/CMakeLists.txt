rtcal_add_gtest(surface paper_quadric SOURCES paper_quadric_test.cc)
rtcal_add_gtest(surface ockert SOURCES ockert_surface_test.cc)
rtcal_add_gtest(surface paraboloid SOURCES paraboloid_test.cc)
rtcal_add_gtest(surface quadric_fit SOURCES quadric_fit_test.cc)
