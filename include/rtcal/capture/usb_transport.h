#pragma once

/// \file
/// The transport seam of the capture module: what the trigger protocols need from USB, and nothing
/// of libusb. `OpenLibusbTransport()` (libusb_transport.h) gives the real implementation; tests may
/// give their own.
///
/// A `UsbTransport` enumerates devices and opens them; an open `UsbDevice` has its interface
/// claimed. Transfers are submitted in batches: every transfer of a batch is submitted back to
/// back, before the first completion is awaited, so that transfers to several devices leave the
/// host as close together as the bus allows (two relay boards fired "at once"). Each transfer
/// carries CLOCK_MONOTONIC stamps taken just before its submission and in its completion.
///
///     auto transport = rtcal::capture::OpenLibusbTransport();
///     for (const auto& info : transport->List({0x16c0, 0x05df})) { ... }
///     auto device = transport->Open(info);
///     rtcal::capture::UsbTransfer t = rtcal::capture::UsbTransfer::ControlIn(
///         *device, rtcal::capture::kRelayGetReport, 8, 500);
///     transport->RunOne(t);  // throws rtcal::DeviceError on failure
///
/// Errors: every failure is an `rtcal::DeviceError` whose `code()` is a `UsbErrorCode` (libusb's
/// own numbering), whose `code_name()` is libusb's name ("LIBUSB_ERROR_TIMEOUT") and whose message
/// carries libusb's description. No call blocks longer than its transfers' `timeout_ms` plus a
/// bounded grace for the cancellation to come back.

#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "rtcal/capture/relay_protocol.h"
#include "rtcal/export.h"

namespace rtcal::capture {

/// libusb's error codes, with libusb's values, so that callers can tell faults apart from
/// `DeviceError::code()` without including libusb.
enum class UsbErrorCode : int {
  kSuccess = 0,
  kIo = -1,             ///< Input/output error.
  kInvalidParam = -2,   ///< Invalid parameter.
  kAccess = -3,         ///< Access denied (insufficient permissions): see `kUdevRuleHint`.
  kNoDevice = -4,       ///< No such device (it may have been disconnected).
  kNotFound = -5,       ///< Entity not found.
  kBusy = -6,           ///< Resource busy (another program holds the interface).
  kTimeout = -7,        ///< Operation timed out.
  kOverflow = -8,       ///< The device sent more data than asked for.
  kPipe = -9,           ///< Pipe error: the device stalled the request.
  kInterrupted = -10,   ///< System call interrupted.
  kNoMemory = -11,      ///< Insufficient memory.
  kNotSupported = -12,  ///< Operation not supported or unimplemented on this platform.
  kOther = -99,         ///< Other error.
};

/// The udev rule that lets a non-root user open the dcttech relay boards, for messages after
/// `UsbErrorCode::kAccess`.
RTCAL_EXPORT const char* UdevRuleHint() noexcept;

/// CLOCK_MONOTONIC now, in nanoseconds (for intervals and ordering).
RTCAL_EXPORT std::int64_t MonotonicNowNs() noexcept;
/// Sleeps until CLOCK_MONOTONIC reaches `when_ns` (at once when it has); resumes after signals.
RTCAL_EXPORT void SleepUntilMonotonicNs(std::int64_t when_ns) noexcept;
/// CLOCK_REALTIME now, in nanoseconds since 1970-01-01 UTC (for wall clock and EXIF only).
RTCAL_EXPORT std::int64_t RealtimeNowNs() noexcept;

/// Which devices `UsbTransport::List` returns. Zero ids and empty strings match anything.
struct UsbMatch {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string product;  ///< Exact product string; empty: any.
  std::string serial;   ///< Exact serial-number string; empty: any.
};

/// One enumerated device, as far as it could be read.
struct RTCAL_EXPORT UsbDeviceInfo {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  int bus = 0;            ///< Bus number.
  int address = 0;        ///< Device address on the bus.
  std::string port_path;  ///< "1-2.3": bus, then the hub ports; stable across re-plugging.
  std::string manufacturer;
  std::string product;
  std::string serial;
  /// 0 when the strings above were read; else the `UsbErrorCode` that opening the device to read
  /// them gave (typically kAccess, with empty strings).
  int open_error = 0;
  /// Text of `open_error` (libusb's name and description).
  std::string open_error_text;
  /// True when this transport holds the device open already (its strings then come from that
  /// handle; `UsbTransport::FindOpen` gives it).
  bool open_here = false;

  /// `16c0:05df "USBRelay2" (bus 1 port 1-2)` for messages.
  std::string Describe() const;
};

class UsbDevice;

/// What kind of transfer `UsbTransfer` is.
enum class UsbTransferType { kControl, kInterrupt };

/// One transfer of a batch: the request, and after `UsbTransport::Run` its outcome.
struct RTCAL_EXPORT UsbTransfer {
  // --- request
  UsbDevice* device = nullptr;  ///< Borrowed; must be open on the transport that runs it.
  UsbTransferType type = UsbTransferType::kControl;
  ControlSetup setup;              ///< Control transfers only.
  std::uint8_t endpoint = 0;       ///< Interrupt only; bit 7 set for IN.
  bool in = false;                 ///< Direction: device to host.
  std::vector<std::uint8_t> data;  ///< OUT: the payload. IN: resized to `length` on submit.
  int length = 0;                  ///< IN: bytes asked for.
  int timeout_ms = 1000;           ///< > 0; after it the transfer is cancelled: kTimeout.
  std::string what;                ///< Short name for messages ("SET_REPORT relay 2 on").

  // --- outcome
  std::int64_t submit_ns = 0;    ///< CLOCK_MONOTONIC just before submission; 0 if never submitted.
  std::int64_t complete_ns = 0;  ///< CLOCK_MONOTONIC in the completion; 0 if it never completed.
  std::exception_ptr error;      ///< Null on success; else a DeviceError.

  /// A control transfer to the device with `payload`.
  static UsbTransfer ControlOut(UsbDevice& device, ControlSetup setup,
                                std::vector<std::uint8_t> payload, int timeout_ms,
                                std::string what = {});
  /// A control transfer from the device asking for `length` bytes.
  static UsbTransfer ControlIn(UsbDevice& device, ControlSetup setup, int length, int timeout_ms,
                               std::string what = {});
  /// An interrupt transfer on `endpoint` (IN when bit 7 is set: `length` bytes asked for, else
  /// `payload` sent).
  static UsbTransfer Interrupt(UsbDevice& device, std::uint8_t endpoint,
                               std::vector<std::uint8_t> payload, int length, int timeout_ms,
                               std::string what = {});

  /// Rethrows `error` when set.
  void Check() const;
};

/// An open device with its interface claimed. Destroying it releases the interface and closes
/// the device. It must not outlive the `UsbTransport` that opened it.
class RTCAL_EXPORT UsbDevice {
 public:
  virtual ~UsbDevice();
  UsbDevice(const UsbDevice&) = delete;
  UsbDevice& operator=(const UsbDevice&) = delete;

  /// What the device was enumerated as.
  virtual const UsbDeviceInfo& info() const = 0;
  /// False once the device was unplugged (seen as a hot-unplug event or a transfer that answered
  /// "no device"); every transfer to it then fails with `UsbErrorCode::kNoDevice`.
  virtual bool connected() const = 0;

 protected:
  UsbDevice() = default;
};

/// Enumeration, opening and transfers. Not thread-safe: use one transport from one thread.
class RTCAL_EXPORT UsbTransport {
 public:
  virtual ~UsbTransport();
  UsbTransport(const UsbTransport&) = delete;
  UsbTransport& operator=(const UsbTransport&) = delete;

  /// The devices now attached that `match`. A device that matches by ids but cannot be opened to
  /// read its strings is listed with `open_error` set when `match` asks for no string, and left
  /// out otherwise.
  virtual std::vector<UsbDeviceInfo> List(const UsbMatch& match) = 0;

  /// Opens the device `info` names (by bus and port path), detaching a kernel driver from its
  /// interface if one is bound, and claims `interface_number`. Throws `DeviceError`: kNoDevice
  /// when it is gone, kAccess without permission (see `UdevRuleHint`), kBusy when another program
  /// holds it.
  virtual std::unique_ptr<UsbDevice> Open(const UsbDeviceInfo& info, int interface_number = 0) = 0;

  /// The device `info` names if this transport holds it open, else null. A device is opened
  /// once: a second `Open` of it fails with kBusy (its interface is claimed).
  virtual UsbDevice* FindOpen(const UsbDeviceInfo& info) = 0;

  /// Submits every transfer of `transfers` back to back, then waits until each has completed,
  /// failed or timed out. Never throws for a transfer's own failure: that is stored in its
  /// `error`. Throws `InvalidArgumentError` for a malformed request (no device, timeout <= 0, a
  /// device of another transport).
  virtual void Run(std::vector<UsbTransfer>& transfers) = 0;

  /// Runs one transfer and throws its error, if any.
  void RunOne(UsbTransfer& transfer);

 protected:
  UsbTransport() = default;
};

}  // namespace rtcal::capture
