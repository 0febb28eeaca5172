# Links OpenCV's core only: the test checks that imgcodecs arrives with the plug-in, not before.
rtcal_add_gtest(image_codecs plugin SOURCES plugin_test.cc LIBS opencv_core)
