# Pure protocol and file tests: no USB at all.
rtcal_add_gtest(capture relay_protocol SOURCES relay_protocol_test.cc)
rtcal_add_gtest(capture exposure_log SOURCES exposure_log_test.cc)
# The trigger protocol over the transport seam, with an in-memory transport.
rtcal_add_gtest(capture relay_trigger SOURCES relay_trigger_test.cc)

# The real libusb code path against umockdev-emulated boards. libumockdev-preload is linked into
# the test binary (kept by --no-as-needed although nothing references it), as libusb's own
# tests/umockdev.c does: it then interposes open()/ioctl() in-process, which also works under
# ASan, unlike running the binary under umockdev-wrapper (LD_PRELOAD before the ASan runtime).
find_library(RTCAL_UMOCKDEV_PRELOAD_LIBRARY NAMES umockdev-preload libumockdev-preload.so.0 REQUIRED)
rtcal_add_gtest(capture libusb_relay
  SOURCES libusb_relay_test.cc umockdev_relay.cc
  LIBS PkgConfig::umockdev fmt::fmt
       "-Wl,--push-state,--no-as-needed" "${RTCAL_UMOCKDEV_PRELOAD_LIBRARY}" "-Wl,--pop-state")

# The rtcal_capture command line, driven in-process against the same emulated boards.
rtcal_add_gtest(capture cli
  SOURCES capture_cli_test.cc umockdev_relay.cc
  LIBS rtcal_capture_cli PkgConfig::umockdev fmt::fmt
       "-Wl,--push-state,--no-as-needed" "${RTCAL_UMOCKDEV_PRELOAD_LIBRARY}" "-Wl,--pop-state")
