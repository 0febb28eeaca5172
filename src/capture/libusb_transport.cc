// The only translation unit of rtcal that talks to libusb. Everything is done with the
// asynchronous API and an event loop bounded by the transfers' own timeouts, so that no call can
// block past them; every libusb failure becomes a DeviceError with libusb's code, name and text.

#include "rtcal/capture/libusb_transport.h"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <utility>

#include <fmt/format.h>
#include <libusb.h>

#include "rtcal/core/error.h"

namespace rtcal::capture {

static_assert(static_cast<int>(UsbErrorCode::kIo) == LIBUSB_ERROR_IO);
static_assert(static_cast<int>(UsbErrorCode::kInvalidParam) == LIBUSB_ERROR_INVALID_PARAM);
static_assert(static_cast<int>(UsbErrorCode::kAccess) == LIBUSB_ERROR_ACCESS);
static_assert(static_cast<int>(UsbErrorCode::kNoDevice) == LIBUSB_ERROR_NO_DEVICE);
static_assert(static_cast<int>(UsbErrorCode::kNotFound) == LIBUSB_ERROR_NOT_FOUND);
static_assert(static_cast<int>(UsbErrorCode::kBusy) == LIBUSB_ERROR_BUSY);
static_assert(static_cast<int>(UsbErrorCode::kTimeout) == LIBUSB_ERROR_TIMEOUT);
static_assert(static_cast<int>(UsbErrorCode::kOverflow) == LIBUSB_ERROR_OVERFLOW);
static_assert(static_cast<int>(UsbErrorCode::kPipe) == LIBUSB_ERROR_PIPE);
static_assert(static_cast<int>(UsbErrorCode::kInterrupted) == LIBUSB_ERROR_INTERRUPTED);
static_assert(static_cast<int>(UsbErrorCode::kNoMemory) == LIBUSB_ERROR_NO_MEM);
static_assert(static_cast<int>(UsbErrorCode::kNotSupported) == LIBUSB_ERROR_NOT_SUPPORTED);
static_assert(static_cast<int>(UsbErrorCode::kOther) == LIBUSB_ERROR_OTHER);

namespace {

// libusb's text for `code`, followed by "(detail)" when one is given.
DeviceError UsbError(const std::string& operation, int code, const std::string& detail = "") {
  const std::string text = libusb_strerror(code);
  return DeviceError(operation, code, libusb_error_name(code),
                     detail.empty() ? text : fmt::format("{} ({})", text, detail));
}

// "LIBUSB_ERROR_ACCESS: Access denied (insufficient permissions)" for messages and logs.
std::string ErrorText(int code) {
  return fmt::format("{}: {}", libusb_error_name(code), libusb_strerror(code));
}

// A completed transfer's status: its name, and the error code it stands for (0: none).
struct TransferStatus {
  int status;
  const char* name;
  int code;
};
constexpr TransferStatus kTransferStatuses[] = {
    {LIBUSB_TRANSFER_COMPLETED, "LIBUSB_TRANSFER_COMPLETED", 0},
    {LIBUSB_TRANSFER_ERROR, "LIBUSB_TRANSFER_ERROR", LIBUSB_ERROR_IO},
    {LIBUSB_TRANSFER_TIMED_OUT, "LIBUSB_TRANSFER_TIMED_OUT", LIBUSB_ERROR_TIMEOUT},
    // Cancelled by the caller; a cancellation at the deadline is a timeout (see Finish).
    {LIBUSB_TRANSFER_CANCELLED, "LIBUSB_TRANSFER_CANCELLED", LIBUSB_ERROR_INTERRUPTED},
    {LIBUSB_TRANSFER_STALL, "LIBUSB_TRANSFER_STALL", LIBUSB_ERROR_PIPE},
    {LIBUSB_TRANSFER_NO_DEVICE, "LIBUSB_TRANSFER_NO_DEVICE", LIBUSB_ERROR_NO_DEVICE},
    {LIBUSB_TRANSFER_OVERFLOW, "LIBUSB_TRANSFER_OVERFLOW", LIBUSB_ERROR_OVERFLOW},
};

const char* TransferTypeName(UsbTransferType type) {
  return type == UsbTransferType::kControl ? "control" : "interrupt";
}

std::string PortPath(libusb_device* device) {
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(device, ports, static_cast<int>(sizeof(ports)));
  std::string path = std::to_string(libusb_get_bus_number(device));
  for (int i = 0; i < n; ++i) path += fmt::format("{}{}", i == 0 ? '-' : '.', ports[i]);
  return path;
}

// Owns a libusb device list.
class DeviceList {
 public:
  explicit DeviceList(libusb_context* context) {
    const ssize_t n = libusb_get_device_list(context, &list_);
    if (n < 0) throw UsbError("libusb_get_device_list", static_cast<int>(n));
    size_ = static_cast<std::size_t>(n);
  }
  ~DeviceList() { libusb_free_device_list(list_, 1); }
  DeviceList(const DeviceList&) = delete;
  DeviceList& operator=(const DeviceList&) = delete;

  libusb_device* const* begin() const { return list_; }
  libusb_device* const* end() const { return list_ + size_; }

 private:
  libusb_device** list_ = nullptr;
  std::size_t size_ = 0;
};

class LibusbTransport;

class LibusbDevice final : public UsbDevice {
 public:
  LibusbDevice(LibusbTransport& transport, libusb_device_handle* handle, UsbDeviceInfo info,
               int claimed_interface);
  ~LibusbDevice() override;

  const UsbDeviceInfo& info() const override { return info_; }
  bool connected() const override { return connected_; }

  libusb_device_handle* handle() const { return handle_; }
  libusb_device* device() const { return libusb_get_device(handle_); }
  const LibusbTransport* transport() const { return transport_; }
  void MarkDisconnected() { connected_ = false; }
  bool claimed() const { return claimed_interface_ >= 0; }

 private:
  LibusbTransport* transport_;
  libusb_device_handle* handle_;
  UsbDeviceInfo info_;
  int claimed_interface_;
  bool connected_ = true;
};

// One transfer in flight: what libusb's completion callback needs. Heap-allocated so that a
// transfer abandoned after a failed cancellation can be leaked safely rather than freed while
// libusb still holds it.
struct Slot {
  UsbTransfer* request = nullptr;
  libusb_transfer* transfer = nullptr;
  std::vector<unsigned char> buffer;
  int* remaining = nullptr;  // null once abandoned
  bool in_flight = false;
  bool done = false;
  bool cancelled_by_deadline = false;
  int status = LIBUSB_TRANSFER_ERROR;
  int actual_length = 0;
  std::int64_t complete_ns = 0;
};

void LIBUSB_CALL OnTransferDone(libusb_transfer* transfer) {
  const std::int64_t now = MonotonicNowNs();  // first: this is the completion stamp
  auto* slot = static_cast<Slot*>(transfer->user_data);
  slot->complete_ns = now;
  slot->status = transfer->status;
  slot->actual_length = transfer->actual_length;
  slot->done = true;
  slot->in_flight = false;
  if (slot->remaining != nullptr) --*slot->remaining;
}

class LibusbTransport final : public UsbTransport {
 public:
  LibusbTransport(const LibusbOptions& options, const Reporter& reporter)
      : options_(options), reporter_(reporter) {
    if (options_.cancel_grace_ms <= 0) {
      throw InvalidArgumentError("cancel_grace_ms", "> 0",
                                 std::to_string(options_.cancel_grace_ms));
    }
    if (options_.string_timeout_ms <= 0) {
      throw InvalidArgumentError("string_timeout_ms", "> 0",
                                 std::to_string(options_.string_timeout_ms));
    }
    const int r = libusb_init(&context_);
    if (r != 0) throw UsbError("libusb_init", r);
    if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0) {
      const int h = libusb_hotplug_register_callback(
          context_, LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, 0, LIBUSB_HOTPLUG_MATCH_ANY,
          LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, &LibusbTransport::OnHotplug, this,
          &hotplug_);
      if (h == 0) {
        hotplug_registered_ = true;
      } else {
        reporter_.Log(LogLevel::kWarning,
                      fmt::format("libusb hot-unplug notification unavailable: {}", ErrorText(h)));
      }
    }
  }

  ~LibusbTransport() override {
    if (hotplug_registered_) libusb_hotplug_deregister_callback(context_, hotplug_);
    libusb_exit(context_);
  }

  std::vector<UsbDeviceInfo> List(const UsbMatch& match) override {
    std::vector<UsbDeviceInfo> found;
    DeviceList devices(context_);
    const bool wants_strings = !match.product.empty() || !match.serial.empty();
    for (libusb_device* device : devices) {
      libusb_device_descriptor descriptor{};
      if (libusb_get_device_descriptor(device, &descriptor) != 0) continue;
      if (match.vendor_id != 0 && descriptor.idVendor != match.vendor_id) continue;
      if (match.product_id != 0 && descriptor.idProduct != match.product_id) continue;

      UsbDeviceInfo info;
      info.vendor_id = descriptor.idVendor;
      info.product_id = descriptor.idProduct;
      info.bus = libusb_get_bus_number(device);
      info.address = libusb_get_device_address(device);
      info.port_path = PortPath(device);

      // A device held open here is not opened a second time (that handle could not claim it).
      if (const LibusbDevice* open = OpenDevice(device)) {
        info.manufacturer = open->info().manufacturer;
        info.product = open->info().product;
        info.serial = open->info().serial;
        info.open_here = true;
      } else if (!ReadStringsOf(device, descriptor, info)) {
        if (!wants_strings) found.push_back(std::move(info));
        continue;
      }
      if (!match.product.empty() && info.product != match.product) continue;
      if (!match.serial.empty() && info.serial != match.serial) continue;
      found.push_back(std::move(info));
    }
    return found;
  }

  UsbDevice* FindOpen(const UsbDeviceInfo& info) override {
    const auto open = std::find_if(open_.begin(), open_.end(), [&](const LibusbDevice* d) {
      return d->claimed() && d->info().bus == info.bus && d->info().port_path == info.port_path;
    });
    return open == open_.end() ? nullptr : *open;
  }

  // Opens `device` just to read its strings into `info`; false (with info.open_error set) when
  // it cannot be opened.
  bool ReadStringsOf(libusb_device* device, const libusb_device_descriptor& descriptor,
                     UsbDeviceInfo& info) {
    libusb_device_handle* handle = nullptr;
    const int r = libusb_open(device, &handle);
    if (r != 0) {
      info.open_error = r;
      info.open_error_text = ErrorText(r);
      return false;
    }
    LibusbDevice open(*this, handle, info, -1);
    ReadStrings(open, descriptor, info);
    return true;
  }

  std::unique_ptr<UsbDevice> Open(const UsbDeviceInfo& info, int interface_number) override {
    const std::string what = fmt::format("open {}", info.Describe());
    DeviceList devices(context_);
    const auto found = std::find_if(devices.begin(), devices.end(), [&](libusb_device* device) {
      return libusb_get_bus_number(device) == info.bus &&
             (info.port_path.empty() ? libusb_get_device_address(device) == info.address
                                     : PortPath(device) == info.port_path);
    });
    if (found == devices.end()) {
      throw UsbError(what, LIBUSB_ERROR_NO_DEVICE, "not attached any more");
    }
    libusb_device* target = *found;
    if (OpenDevice(target) != nullptr && FindOpen(info) != nullptr) {
      throw UsbError(what, LIBUSB_ERROR_BUSY, "already open in this program");
    }
    libusb_device_handle* handle = nullptr;
    int r = libusb_open(target, &handle);
    if (r != 0) throw UsbError(fmt::format("libusb_open({})", info.Describe()), r);
    // Not supported off Linux; there, no kernel driver holds the interface anyway.
    libusb_set_auto_detach_kernel_driver(handle, 1);
    r = libusb_claim_interface(handle, interface_number);
    if (r != 0) {
      libusb_close(handle);
      throw UsbError(fmt::format("libusb_claim_interface({}, interface {})", info.Describe(),
                                 interface_number),
                     r);
    }
    return std::make_unique<LibusbDevice>(*this, handle, info, interface_number);
  }

  void Run(std::vector<UsbTransfer>& transfers) override {
    for (auto& t : transfers) Validate(t);

    int remaining = 0;
    int max_timeout_ms = 0;
    std::vector<std::unique_ptr<Slot>> slots;
    slots.reserve(transfers.size());
    // Fill every transfer first, so that the submissions below follow each other as closely as
    // the host allows.
    for (auto& t : transfers) {
      t.submit_ns = 0;
      t.complete_ns = 0;
      t.error = nullptr;
      auto slot = std::make_unique<Slot>();
      slot->request = &t;
      auto* device = static_cast<LibusbDevice*>(t.device);
      if (!device->connected()) {
        t.error = std::make_exception_ptr(
            UsbError(Operation(t), LIBUSB_ERROR_NO_DEVICE, "the device was unplugged"));
      } else if ((slot->transfer = libusb_alloc_transfer(0)) == nullptr) {
        t.error = std::make_exception_ptr(UsbError(Operation(t), LIBUSB_ERROR_NO_MEM));
      } else {
        Fill(*slot, *device);
        max_timeout_ms = std::max(max_timeout_ms, t.timeout_ms);
      }
      slots.push_back(std::move(slot));
    }
    for (auto& slot : slots) {
      if (slot->transfer == nullptr) continue;
      slot->remaining = &remaining;
      slot->request->submit_ns = MonotonicNowNs();
      const int r = libusb_submit_transfer(slot->transfer);
      if (r != 0) {
        slot->request->error = std::make_exception_ptr(UsbError(Operation(*slot->request), r));
        if (r == LIBUSB_ERROR_NO_DEVICE)
          MarkGone(static_cast<LibusbDevice*>(slot->request->device));
        continue;
      }
      slot->in_flight = true;
      ++remaining;
    }

    WaitForCompletion(slots, remaining, max_timeout_ms);

    for (auto& slot : slots) {
      if (slot->transfer == nullptr) continue;
      if (slot->in_flight) {
        // libusb did not give the transfer back even after cancellation: it may still write into
        // the buffer, so transfer and slot are deliberately leaked rather than freed.
        slot->remaining = nullptr;
        slot->request->error = std::make_exception_ptr(UsbError(
            Operation(*slot->request), LIBUSB_ERROR_TIMEOUT,
            fmt::format("no completion within {} ms, nor after cancellation; transfer abandoned",
                        slot->request->timeout_ms)));
        slot.release();
        continue;
      }
      if (slot->done) Finish(*slot);  // else its submission failed: error already set
      libusb_free_transfer(slot->transfer);
      slot->transfer = nullptr;
    }
  }

  void Unregister(const LibusbDevice* device) {
    open_.erase(std::remove(open_.begin(), open_.end(), device), open_.end());
  }
  void Register(LibusbDevice* device) { open_.push_back(device); }

 private:
  static int LIBUSB_CALL OnHotplug(libusb_context*, libusb_device* device,
                                   libusb_hotplug_event event, void* user_data) {
    if (event != LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT) return 0;
    auto* self = static_cast<LibusbTransport*>(user_data);
    for (LibusbDevice* open : self->open_) {
      if (open->device() == device) self->MarkGone(open);
    }
    return 0;  // stay registered
  }

  const LibusbDevice* OpenDevice(libusb_device* device) const {
    const auto open = std::find_if(open_.begin(), open_.end(), [&](const LibusbDevice* d) {
      return d->claimed() && d->device() == device;
    });
    return open == open_.end() ? nullptr : *open;
  }

  void MarkGone(LibusbDevice* device) {
    if (!device->connected()) return;
    device->MarkDisconnected();
    reporter_.Log(LogLevel::kWarning, fmt::format("{} was unplugged", device->info().Describe()));
  }

  void Validate(const UsbTransfer& t) const {
    if (t.device == nullptr) throw InvalidArgumentError("UsbTransfer::device", "set", "null");
    const auto* device = dynamic_cast<const LibusbDevice*>(t.device);
    if (device == nullptr || device->transport() != this) {
      throw InvalidArgumentError("UsbTransfer::device must be opened by the transport running it");
    }
    if (t.timeout_ms <= 0) {
      throw InvalidArgumentError("timeout_ms", "> 0", std::to_string(t.timeout_ms));
    }
    const int bytes = t.in ? t.length : static_cast<int>(t.data.size());
    if (bytes < 0 || (t.type == UsbTransferType::kControl && bytes > 0xFFFF)) {
      throw InvalidArgumentError("transfer length", "in 0..65535 bytes", std::to_string(bytes));
    }
  }

  std::string Operation(const UsbTransfer& t) const {
    return fmt::format("{} ({} transfer, timeout {} ms) on {}",
                       t.what.empty() ? "transfer" : t.what, TransferTypeName(t.type), t.timeout_ms,
                       t.device->info().Describe());
  }

  static void Fill(Slot& slot, const LibusbDevice& device) {
    UsbTransfer& t = *slot.request;
    const int bytes = t.in ? t.length : static_cast<int>(t.data.size());
    const bool control = t.type == UsbTransferType::kControl;
    // A control transfer's data follow its setup packet in the one buffer.
    const std::size_t offset = control ? std::size_t{LIBUSB_CONTROL_SETUP_SIZE} : 0;
    slot.buffer.assign(offset + static_cast<std::size_t>(bytes), 0);
    if (!t.in && bytes > 0) std::memcpy(slot.buffer.data() + offset, t.data.data(), t.data.size());
    const auto timeout = static_cast<unsigned>(t.timeout_ms);
    if (control) {
      libusb_fill_control_setup(slot.buffer.data(), t.setup.request_type, t.setup.request,
                                t.setup.value, t.setup.index, static_cast<std::uint16_t>(bytes));
      libusb_fill_control_transfer(slot.transfer, device.handle(), slot.buffer.data(),
                                   &OnTransferDone, &slot, timeout);
    } else {
      libusb_fill_interrupt_transfer(slot.transfer, device.handle(), t.endpoint, slot.buffer.data(),
                                     bytes, &OnTransferDone, &slot, timeout);
    }
  }

  // Runs libusb's event loop until every submitted transfer is back. libusb cancels each transfer
  // at its own timeout; should that cancellation not come back, the transfers are cancelled again
  // after the grace, and abandoned after a second grace. So this returns within
  // max_timeout_ms + 2 * cancel_grace_ms whatever the device does.
  void WaitForCompletion(std::vector<std::unique_ptr<Slot>>& slots, int& remaining,
                         int max_timeout_ms) {
    const std::int64_t grace_ns = std::int64_t{options_.cancel_grace_ms} * 1'000'000;
    std::int64_t deadline = MonotonicNowNs() + std::int64_t{max_timeout_ms} * 1'000'000 + grace_ns;
    bool cancelled = false;
    while (remaining > 0) {
      const std::int64_t now = MonotonicNowNs();
      if (now >= deadline) {
        if (cancelled) break;
        for (auto& slot : slots) {
          if (!slot->in_flight) continue;
          slot->cancelled_by_deadline = true;
          libusb_cancel_transfer(slot->transfer);
        }
        cancelled = true;
        deadline = now + grace_ns;
        continue;
      }
      const std::int64_t wait_ns = std::min<std::int64_t>(deadline - now, 100'000'000);
      timeval tv{};
      tv.tv_sec = static_cast<time_t>(wait_ns / 1'000'000'000);
      tv.tv_usec = static_cast<suseconds_t>((wait_ns % 1'000'000'000) / 1000);
      const int r = libusb_handle_events_timeout_completed(context_, &tv, nullptr);
      if (r != 0 && r != LIBUSB_ERROR_INTERRUPTED && r != LIBUSB_ERROR_TIMEOUT) {
        reporter_.Log(LogLevel::kWarning, fmt::format("libusb_handle_events: {}", ErrorText(r)));
      }
    }
  }

  void Finish(Slot& slot) {
    UsbTransfer& t = *slot.request;
    t.complete_ns = slot.complete_ns;
    const auto known =
        std::find_if(std::begin(kTransferStatuses), std::end(kTransferStatuses),
                     [&](const TransferStatus& s) { return s.status == slot.status; });
    const bool listed = known != std::end(kTransferStatuses);
    int code = listed ? known->code : LIBUSB_ERROR_IO;
    if (slot.status == LIBUSB_TRANSFER_CANCELLED && slot.cancelled_by_deadline) {
      code = LIBUSB_ERROR_TIMEOUT;
    }
    if (code == LIBUSB_ERROR_NO_DEVICE) MarkGone(static_cast<LibusbDevice*>(t.device));
    if (code != 0) {
      t.error = std::make_exception_ptr(
          UsbError(Operation(t), code, listed ? known->name : "unknown transfer status"));
      return;
    }
    const std::size_t offset =
        t.type == UsbTransferType::kControl ? std::size_t{LIBUSB_CONTROL_SETUP_SIZE} : 0;
    const auto actual = static_cast<std::size_t>(std::max(slot.actual_length, 0));
    if (t.in) {
      const auto* begin = slot.buffer.data() + offset;
      t.data.assign(begin, begin + std::min(actual, slot.buffer.size() - offset));
    } else if (actual < t.data.size()) {
      t.error = std::make_exception_ptr(
          UsbError(Operation(t), LIBUSB_ERROR_IO,
                   fmt::format("short write: {} of {} bytes accepted", actual, t.data.size())));
    }
  }

  // The string descriptors are read through Run, like every other transfer, so that a wedged
  // device cannot block the listing past string_timeout_ms.
  std::vector<std::uint8_t> ReadStringDescriptor(LibusbDevice& device, std::uint8_t index,
                                                 std::uint16_t language, const std::string& what) {
    const ControlSetup setup{0x80, LIBUSB_REQUEST_GET_DESCRIPTOR,
                             static_cast<std::uint16_t>((LIBUSB_DT_STRING << 8) | index), language};
    UsbTransfer t = UsbTransfer::ControlIn(device, setup, 255, options_.string_timeout_ms, what);
    RunOne(t);
    return t.data;
  }

  std::string ReadString(LibusbDevice& device, std::uint8_t index, std::uint16_t language) {
    if (index == 0) return {};
    const auto d = ReadStringDescriptor(device, index, language,
                                        fmt::format("GET_DESCRIPTOR string {}", index));
    if (d.size() < 2 || d[1] != LIBUSB_DT_STRING) return {};
    const std::size_t end = std::min<std::size_t>(d.size(), d[0]);
    std::string text;
    for (std::size_t i = 2; i + 1 < end; i += 2) {
      const unsigned unit = d[i] | (unsigned{d[i + 1]} << 8);
      text += unit < 0x80 ? static_cast<char>(unit) : '?';
    }
    return text;
  }

  void ReadStrings(LibusbDevice& device, const libusb_device_descriptor& descriptor,
                   UsbDeviceInfo& info) {
    try {
      // String 0 lists the languages; use the first.
      const auto d = ReadStringDescriptor(device, 0, 0, "GET_DESCRIPTOR string languages");
      const std::uint16_t language =
          d.size() >= 4 ? static_cast<std::uint16_t>(d[2] | (d[3] << 8)) : 0x0409;
      info.manufacturer = ReadString(device, descriptor.iManufacturer, language);
      info.product = ReadString(device, descriptor.iProduct, language);
      info.serial = ReadString(device, descriptor.iSerialNumber, language);
    } catch (const DeviceError& e) {
      info.open_error = e.code();
      info.open_error_text = e.what();
    }
  }

  LibusbOptions options_;
  Reporter reporter_;
  libusb_context* context_ = nullptr;
  libusb_hotplug_callback_handle hotplug_{};
  bool hotplug_registered_ = false;
  std::vector<LibusbDevice*> open_;
};

LibusbDevice::LibusbDevice(LibusbTransport& transport, libusb_device_handle* handle,
                           UsbDeviceInfo info, int claimed_interface)
    : transport_(&transport),
      handle_(handle),
      info_(std::move(info)),
      claimed_interface_(claimed_interface) {
  transport.Register(this);
}

LibusbDevice::~LibusbDevice() {
  transport_->Unregister(this);
  // Releasing re-attaches the kernel driver that auto-detach removed; on an unplugged device it
  // fails harmlessly.
  if (claimed_interface_ >= 0) libusb_release_interface(handle_, claimed_interface_);
  libusb_close(handle_);
}

}  // namespace

std::unique_ptr<UsbTransport> OpenLibusbTransport(const LibusbOptions& options,
                                                  const Reporter& reporter) {
  return std::make_unique<LibusbTransport>(options, reporter);
}

}  // namespace rtcal::capture
