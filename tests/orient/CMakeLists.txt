rtcal_add_gtest(orient intersection SOURCES intersection_test.cc)
rtcal_add_gtest(orient resection SOURCES resection_test.cc)
rtcal_add_gtest(orient absolute_orientation SOURCES absolute_orientation_test.cc)
