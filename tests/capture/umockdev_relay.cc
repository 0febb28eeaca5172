#include "umockdev_relay.h"

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

namespace rtcal::capture::testing {
namespace {

constexpr int kSetupBytes = 8;

// Device descriptor (USB 1.1, EP0 8 bytes, 16c0:05df, iManufacturer 1, iProduct 2, no serial, one
// configuration), then the configuration: one HID interface with one interrupt-IN endpoint, as
// the dcttech boards report.
constexpr const char* kDescriptors =
    "1201100100000008c016df05000101020001"
    "090222000101008032"
    "090400000103000000"
    "092101010001221600"
    "07058103080014";

gboolean OnHandleIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer user_data) {
  return static_cast<FakeRelayBoard*>(user_data)->HandleIoctl(client) ? TRUE : FALSE;
}

void Complete(UMockdevIoctlClient* client, int error_number) {
  umockdev_ioctl_client_complete(client, error_number == 0 ? 0 : -1, error_number);
}

}  // namespace

FakeRelayBoard::FakeRelayBoard(std::string product, std::string board_id, int channels,
                               std::string sys_path, std::string dev_node)
    : product_(std::move(product)),
      board_id_(std::move(board_id)),
      channels_(channels),
      sys_path_(std::move(sys_path)),
      dev_node_(std::move(dev_node)) {}

FakeRelayBoard::~FakeRelayBoard() {
  for (auto* list : {&ready_, &hanging_, &discarded_}) {
    for (Pending& p : *list) umockdev_ioctl_data_unref(p.urb);
  }
}

void FakeRelayBoard::SetStallStateReads(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  stall_state_reads_ = on;
}
void FakeRelayBoard::SetHangSwitches(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  hang_switches_ = on;
}
void FakeRelayBoard::SetStuckRelay(int relay) {
  std::lock_guard<std::mutex> lock(mutex_);
  stuck_relay_ = relay;
}
void FakeRelayBoard::SetUnplugged() {
  std::lock_guard<std::mutex> lock(mutex_);
  unplugged_ = true;
}
void FakeRelayBoard::SetUnplugAfterSwitches(int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  switches_until_unplug_ = count;
}
std::vector<RelaySwitch> FakeRelayBoard::switches() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return switches_;
}
std::uint8_t FakeRelayBoard::mask() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return mask_;
}
int FakeRelayBoard::discards() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return discards_;
}

std::vector<std::uint8_t> FakeRelayBoard::StringDescriptor(int index) const {
  std::string text;
  if (index == 1) {
    text = "www.dcttech.com";
  } else if (index == 2) {
    text = product_;
  } else {
    return {};
  }
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(2 + 2 * text.size()), 0x03};
  for (char c : text) {
    d.push_back(static_cast<std::uint8_t>(c));
    d.push_back(0);
  }
  return d;
}

bool FakeRelayBoard::Answer(const std::uint8_t* setup, const std::uint8_t* payload,
                            int payload_length, std::vector<std::uint8_t>& response, bool& hang) {
  const std::uint8_t request_type = setup[0];
  const std::uint8_t request = setup[1];
  const int value = setup[2] | (setup[3] << 8);
  const int length = setup[6] | (setup[7] << 8);
  hang = false;
  if (request_type == 0x80 && request == 0x06 && (value >> 8) == 0x03) {  // GET_DESCRIPTOR string
    const int index = value & 0xFF;
    response =
        index == 0 ? std::vector<std::uint8_t>{4, 0x03, 0x09, 0x04} : StringDescriptor(index);
    if (response.empty()) return false;
    if (static_cast<int>(response.size()) > length)
      response.resize(static_cast<std::size_t>(length));
    return true;
  }
  if (request_type == 0x20 && request == 0x09 && value == 0x0300) {  // SET_REPORT
    if (payload_length < kRelayReportBytes) return false;
    RelayReport report{};
    std::memcpy(report.data(), payload, report.size());
    RelaySwitch command;
    try {
      command = DecodeRelaySwitch(report);
    } catch (const std::exception&) {
      return false;
    }
    if (command.relay > channels_) return false;
    if (switches_until_unplug_ == 0) {
      unplugged_ = true;  // this URB and every later one fail with ENODEV
      return true;
    }
    if (switches_until_unplug_ > 0) --switches_until_unplug_;
    switches_.push_back(command);
    if (hang_switches_) {
      hang = true;
      return true;
    }
    mask_ = ExpectedRelayMask(mask_, command, channels_);
    response.assign(report.begin(), report.end());  // OUT: actual_length counts the payload
    return true;
  }
  if (request_type == 0xA0 && request == 0x01 && value == 0x0300) {  // GET_REPORT
    if (stall_state_reads_) return false;
    std::uint8_t reported = mask_;
    if (stuck_relay_ != 0) reported = static_cast<std::uint8_t>(reported & ~RelayBit(stuck_relay_));
    const RelayReport state = EncodeRelayState(board_id_, reported);
    response.assign(state.begin(), state.end());
    return true;
  }
  return false;
}

bool FakeRelayBoard::HandleIoctl(UMockdevIoctlClient* client) {
  std::lock_guard<std::mutex> lock(mutex_);
  const unsigned long request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);

  switch (request) {
    case USBDEVFS_GET_CAPABILITIES: {
      UMockdevIoctlData* caps = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), nullptr);
      *reinterpret_cast<guint32*>(caps->data) =
          USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
          USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
      Complete(client, 0);
      umockdev_ioctl_data_unref(caps);
      return true;
    }
    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_DISCONNECT_CLAIM:
    case USBDEVFS_CLEAR_HALT:
    case USBDEVFS_RESET:
    case USBDEVFS_RESETEP:
      Complete(client, unplugged_ ? ENODEV : 0);
      return true;
    case USBDEVFS_GETDRIVER:
    case USBDEVFS_IOCTL:
      Complete(client, ENODATA);  // no kernel driver bound
      return true;

    case USBDEVFS_SUBMITURB: {
      if (unplugged_) {
        Complete(client, ENODEV);
        return true;
      }
      UMockdevIoctlData* urb_data =
          umockdev_ioctl_data_resolve(arg, 0, sizeof(struct usbdevfs_urb), nullptr);
      auto* urb = reinterpret_cast<struct usbdevfs_urb*>(urb_data->data);
      Pending pending;
      pending.urb = urb_data;  // keeps the reference resolve gave
      bool hang = true;        // non-control URBs (the interrupt endpoint) never complete
      if (urb->type == USBDEVFS_URB_TYPE_CONTROL && urb->buffer_length >= kSetupBytes) {
        UMockdevIoctlData* buffer =
            umockdev_ioctl_data_resolve(urb_data, offsetof(struct usbdevfs_urb, buffer),
                                        static_cast<gsize>(urb->buffer_length), nullptr);
        const std::uint8_t* bytes = buffer->data;
        pending.in = (bytes[0] & 0x80) != 0;  // a control URB's direction is in its setup
        if (!Answer(bytes, bytes + kSetupBytes, urb->buffer_length - kSetupBytes, pending.response,
                    hang)) {
          pending.status = -EPIPE;
          pending.response.clear();
          hang = false;
        }
        umockdev_ioctl_data_unref(buffer);
      }
      if (unplugged_) {  // pulled out by this very command
        umockdev_ioctl_data_unref(urb_data);
        Complete(client, ENODEV);
        return true;
      }
      (hang ? hanging_ : ready_).push_back(std::move(pending));
      Complete(client, 0);
      return true;
    }

    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
      Pending pending;
      int status = 0;
      if (!discarded_.empty()) {
        pending = std::move(discarded_.front());
        discarded_.erase(discarded_.begin());
        pending.response.clear();
        status = -ENOENT;
      } else if (!ready_.empty()) {
        pending = std::move(ready_.front());
        ready_.erase(ready_.begin());
        status = pending.status;
      } else {
        Complete(client, EAGAIN);
        return true;
      }
      auto* urb = reinterpret_cast<struct usbdevfs_urb*>(pending.urb->data);
      const bool in = pending.in;
      // Control URBs carry the setup packet first; actual_length counts the data stage only.
      // urb->buffer is umockdev's local copy (resolved at submission); it is written back to
      // the client when this reap completes.
      if (in && !pending.response.empty()) {
        std::memcpy(static_cast<std::uint8_t*>(urb->buffer) + kSetupBytes, pending.response.data(),
                    pending.response.size());
      }
      urb->actual_length = static_cast<int>(pending.response.size());
      urb->status = status;
      UMockdevIoctlData* urb_pointer =
          umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
      umockdev_ioctl_data_set_ptr(urb_pointer, 0, pending.urb);
      Complete(client, 0);
      umockdev_ioctl_data_unref(urb_pointer);
      umockdev_ioctl_data_unref(pending.urb);
      return true;
    }

    case USBDEVFS_DISCARDURB: {
      const auto address = reinterpret_cast<gulong>(*reinterpret_cast<void**>(arg->data));
      for (auto* list : {&hanging_, &ready_}) {
        for (auto it = list->begin(); it != list->end(); ++it) {
          if (it->urb->client_addr != address) continue;
          discarded_.push_back(std::move(*it));
          list->erase(it);
          ++discards_;
          Complete(client, 0);
          return true;
        }
      }
      Complete(client, EINVAL);
      return true;
    }

    default:
      return false;
  }
}

UmockdevBench::UmockdevBench() {
  testbed_ = umockdev_testbed_new();
  if (testbed_ == nullptr) throw std::runtime_error("umockdev_testbed_new failed");
  if (!umockdev_in_mock_environment()) {
    throw std::runtime_error("not in a umockdev environment: is libumockdev-preload linked?");
  }
}

UmockdevBench::~UmockdevBench() {
  for (UMockdevIoctlBase* handler : handlers_) g_object_unref(handler);
  g_object_unref(testbed_);
}

FakeRelayBoard& UmockdevBench::AddRelayBoard(const std::string& product,
                                             const std::string& board_id, int channels) {
  return Add(product, board_id, channels);
}

FakeRelayBoard& UmockdevBench::AddOtherVusbDevice(const std::string& product) {
  return Add(product, "OTHER", 1);
}

FakeRelayBoard& UmockdevBench::Add(const std::string& product, const std::string& board_id,
                                   int channels) {
  const int address = next_address_++;
  const std::string dev_node = fmt::format("/dev/bus/usb/001/{:03}", address);
  const std::string sys_path = fmt::format("/sys/devices/usb1/1-{}", address);
  boards_.push_back(
      std::make_unique<FakeRelayBoard>(product, board_id, channels, sys_path, dev_node));
  FakeRelayBoard& board = *boards_.back();

  // The handler first, so the node answers as soon as libusb can see it.
  UMockdevIoctlBase* handler = umockdev_ioctl_base_new();
  handlers_.push_back(handler);
  g_signal_connect_after(handler, "handle-ioctl", G_CALLBACK(OnHandleIoctl), &board);
  GError* error = nullptr;
  if (!umockdev_testbed_attach_ioctl(testbed_, dev_node.c_str(), handler, &error)) {
    const std::string message = error != nullptr ? error->message : "?";
    g_clear_error(&error);
    throw std::runtime_error("umockdev_testbed_attach_ioctl: " + message);
  }
  const std::string description = fmt::format(
      "P: /devices/usb1/1-{0}\n"
      "N: bus/usb/001/{0:03}\n"
      "E: SUBSYSTEM=usb\n"
      "E: DEVTYPE=usb_device\n"
      "E: DRIVER=usb\n"
      "E: BUSNUM=001\n"
      "E: DEVNUM={0:03}\n"
      "E: DEVNAME=/dev/bus/usb/001/{0:03}\n"
      "A: busnum=1\\n\n"
      "A: devnum={0}\\n\n"
      "A: bConfigurationValue=1\\n\n"
      "A: speed=12\\n\n"
      "H: descriptors={1}\n",
      address, kDescriptors);
  if (!umockdev_testbed_add_from_string(testbed_, description.c_str(), &error)) {
    const std::string message = error != nullptr ? error->message : "?";
    g_clear_error(&error);
    throw std::runtime_error("umockdev_testbed_add_from_string: " + message);
  }
  return board;
}

void UmockdevBench::Unplug(FakeRelayBoard& board) {
  board.SetUnplugged();
  umockdev_testbed_uevent(testbed_, board.sys_path().c_str(), "remove");
}

}  // namespace rtcal::capture::testing
