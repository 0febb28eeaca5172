rtcal_add_gtest(geo site_frame SOURCES site_frame_test.cc)
