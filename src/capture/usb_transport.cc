#include "rtcal/capture/usb_transport.h"

#include <cerrno>

#include <fmt/format.h>
#include <time.h>

namespace rtcal::capture {
namespace {

std::int64_t NowNs(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::int64_t MonotonicNowNs() noexcept { return NowNs(CLOCK_MONOTONIC); }
std::int64_t RealtimeNowNs() noexcept { return NowNs(CLOCK_REALTIME); }

void SleepUntilMonotonicNs(std::int64_t when_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(when_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(when_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

const char* UdevRuleHint() noexcept {
  return "Give your user access to the relay boards with a udev rule, as root:\n"
         "  echo 'SUBSYSTEM==\"usb\", ATTRS{idVendor}==\"16c0\", ATTRS{idProduct}==\"05df\", "
         "MODE=\"0660\", GROUP=\"plugdev\", TAG+=\"uaccess\"' "
         "> /etc/udev/rules.d/50-rtcal-usbrelay.rules\n"
         "  udevadm control --reload-rules && udevadm trigger\n"
         "then re-plug the board (and be in group plugdev, or logged in at the seat).";
}

std::string UsbDeviceInfo::Describe() const {
  std::string text = fmt::format("{:04x}:{:04x}", vendor_id, product_id);
  if (!product.empty()) text += fmt::format(" \"{}\"", product);
  if (!serial.empty()) text += fmt::format(" serial \"{}\"", serial);
  text += fmt::format(" (bus {} port {})", bus, port_path.empty() ? "?" : port_path);
  return text;
}

UsbTransfer UsbTransfer::ControlIn(UsbDevice& device, ControlSetup setup, int length,
                                   int timeout_ms, std::string what) {
  UsbTransfer t;
  t.device = &device;
  t.type = UsbTransferType::kControl;
  t.setup = setup;
  t.in = true;
  t.length = length;
  t.timeout_ms = timeout_ms;
  t.what = std::move(what);
  return t;
}

UsbTransfer UsbTransfer::ControlOut(UsbDevice& device, ControlSetup setup,
                                    std::vector<std::uint8_t> payload, int timeout_ms,
                                    std::string what) {
  UsbTransfer t =
      ControlIn(device, setup, static_cast<int>(payload.size()), timeout_ms, std::move(what));
  t.in = false;
  t.data = std::move(payload);
  return t;
}

UsbTransfer UsbTransfer::Interrupt(UsbDevice& device, std::uint8_t endpoint,
                                   std::vector<std::uint8_t> payload, int length, int timeout_ms,
                                   std::string what) {
  UsbTransfer t;
  t.device = &device;
  t.type = UsbTransferType::kInterrupt;
  t.endpoint = endpoint;
  t.in = (endpoint & 0x80) != 0;
  t.data = std::move(payload);
  t.length = t.in ? length : static_cast<int>(t.data.size());
  t.timeout_ms = timeout_ms;
  t.what = std::move(what);
  return t;
}

void UsbTransfer::Check() const {
  if (error) std::rethrow_exception(error);
}

UsbDevice::~UsbDevice() = default;
UsbTransport::~UsbTransport() = default;

void UsbTransport::RunOne(UsbTransfer& transfer) {
  std::vector<UsbTransfer> batch;
  batch.push_back(std::move(transfer));
  Run(batch);
  transfer = std::move(batch.front());
  transfer.Check();
}

}  // namespace rtcal::capture
