# capture: the libusb transport, the dcttech relay protocol and trigger, the exposure log.
# libusb_transport.cc is the only file of rtcal that includes <libusb.h>.
target_sources(rtcal PRIVATE
  exposure_log.cc
  exposure_sequence.cc
  exposure_trigger.cc
  file_io.cc
  libusb_transport.cc
  relay_board.cc
  relay_protocol.cc
  trigger_calibration.cc
  usb_transport.cc)
target_link_libraries(rtcal PRIVATE PkgConfig::libusb)
