#pragma once

/// \file
/// The real transport: libusb-1.0's asynchronous API, behind `UsbTransport`. libusb itself stays
/// out of rtcal's headers.
///
///     rtcal::Reporter reporter;  // receives hot-unplug notices and libusb warnings
///     auto transport = rtcal::capture::OpenLibusbTransport({}, reporter);
///
/// Open devices are claimed with the kernel driver detached automatically (and re-attached when
/// the device is closed). Hot-unplug is watched where libusb supports it (Linux): an unplugged
/// device reports `connected() == false` and every further transfer to it fails with
/// `UsbErrorCode::kNoDevice`.

#include <memory>

#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/progress.h"
#include "rtcal/export.h"

namespace rtcal::capture {

struct LibusbOptions {
  /// Extra time after a transfer's own timeout for its cancellation to come back before
  /// `UsbTransport::Run` gives up on it (reports kTimeout and abandons the transfer), in ms.
  int cancel_grace_ms = 1000;
  /// Timeout of each string-descriptor read while listing devices, in ms.
  int string_timeout_ms = 500;
};

/// Initialises a libusb context. Throws `DeviceError` with libusb's code when libusb cannot start
/// (no usbfs, out of memory). `reporter` is copied.
RTCAL_EXPORT std::unique_ptr<UsbTransport> OpenLibusbTransport(const LibusbOptions& options = {},
                                                               const Reporter& reporter = {});

}  // namespace rtcal::capture
