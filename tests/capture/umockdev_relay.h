#pragma once

// Emulated dcttech relay boards for tests of the real libusb code path: a umockdev testbed
// (sysfs + /dev/bus/usb nodes) with one ioctl handler per board that answers usbfs the way a
// board's EP0 would. The test binary links libumockdev-preload, so libusb's open()/ioctl() calls
// land here. Create the bench and its boards before the first libusb_init of the test.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "rtcal/capture/relay_protocol.h"

typedef struct _UMockdevTestbed UMockdevTestbed;
typedef struct _UMockdevIoctlBase UMockdevIoctlBase;
typedef struct _UMockdevIoctlClient UMockdevIoctlClient;
typedef struct _UMockdevIoctlData UMockdevIoctlData;

namespace rtcal::capture::testing {

/// One emulated board. Its faults can be switched on at any time; the handler runs on umockdev's
/// worker thread, so everything is behind a mutex.
class FakeRelayBoard {
 public:
  FakeRelayBoard(std::string product, std::string board_id, int channels, std::string sys_path,
                 std::string dev_node);
  ~FakeRelayBoard();

  const std::string& board_id() const { return board_id_; }
  const std::string& sys_path() const { return sys_path_; }
  const std::string& dev_node() const { return dev_node_; }

  /// GET_REPORT is answered with a STALL (the URB completes with -EPIPE).
  void SetStallStateReads(bool on);
  /// SET_REPORT is accepted and never completes (until libusb discards it).
  void SetHangSwitches(bool on);
  /// `relay` never reads back as on (a welded-open contact); 0 for none.
  void SetStuckRelay(int relay);
  /// Every URB from now on fails with ENODEV.
  void SetUnplugged();
  /// After `count` more switch commands, the board behaves as unplugged (as SetUnplugged).
  void SetUnplugAfterSwitches(int count);

  /// The switch commands received, in order.
  std::vector<RelaySwitch> switches() const;
  /// The relay mask now.
  std::uint8_t mask() const;
  /// URBs discarded by libusb (cancellations, e.g. after a timeout).
  int discards() const;

  /// The usbfs ioctl handler (umockdev's "handle-ioctl" signal).
  bool HandleIoctl(UMockdevIoctlClient* client);

 private:
  struct Pending {
    UMockdevIoctlData* urb = nullptr;  // a reference held until reaped
    std::vector<std::uint8_t> response;
    int status = 0;
    bool in = false;  // device to host: response is copied into the buffer
  };

  // Computes the answer to a control request; false to stall it.
  bool Answer(const std::uint8_t* setup, const std::uint8_t* payload, int payload_length,
              std::vector<std::uint8_t>& response, bool& hang);
  std::vector<std::uint8_t> StringDescriptor(int index) const;

  const std::string product_;
  const std::string board_id_;
  const int channels_;
  const std::string sys_path_;
  const std::string dev_node_;

  mutable std::mutex mutex_;
  std::uint8_t mask_ = 0;
  bool stall_state_reads_ = false;
  bool hang_switches_ = false;
  int stuck_relay_ = 0;
  bool unplugged_ = false;
  int switches_until_unplug_ = -1;  // < 0: never
  int discards_ = 0;
  std::vector<RelaySwitch> switches_;
  std::vector<Pending> ready_;
  std::vector<Pending> hanging_;
  std::vector<Pending> discarded_;
};

/// A umockdev testbed holding emulated boards on bus 1.
class UmockdevBench {
 public:
  UmockdevBench();
  ~UmockdevBench();
  UmockdevBench(const UmockdevBench&) = delete;
  UmockdevBench& operator=(const UmockdevBench&) = delete;

  /// Adds a board ("USBRelay2", "BITFT", 2 relays) at the next device address.
  FakeRelayBoard& AddRelayBoard(const std::string& product, const std::string& board_id,
                                int channels);
  /// Adds a device with the dcttech VID/PID but another product string (another V-USB gadget).
  FakeRelayBoard& AddOtherVusbDevice(const std::string& product);
  /// Unplugs `board`: its URBs fail with ENODEV and a "remove" uevent is sent.
  void Unplug(FakeRelayBoard& board);

 private:
  FakeRelayBoard& Add(const std::string& product, const std::string& board_id, int channels);

  UMockdevTestbed* testbed_ = nullptr;
  std::vector<std::unique_ptr<FakeRelayBoard>> boards_;
  std::vector<UMockdevIoctlBase*> handlers_;
  int next_address_ = 2;
};

}  // namespace rtcal::capture::testing
