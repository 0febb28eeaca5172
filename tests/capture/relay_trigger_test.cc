// RelayTrigger and RelayBoard over the transport seam, with an in-memory transport instead of
// USB: the protocol layer on its own, with a deterministic clock (stamps are counters, not time).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/relay_board.h"
#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"

namespace rtcal::capture {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct MemoryBoard {
  explicit MemoryBoard(std::string board_id) : id(std::move(board_id)) {}
  std::string id;
  int channels = 2;
  std::uint8_t mask = 0;
  std::uint8_t stuck_on = 0;   // relays that never release
  int fail_switches_with = 0;  // a UsbErrorCode for every SET_REPORT, 0: none
  std::vector<RelaySwitch> switches;
};

class MemoryDevice : public UsbDevice {
 public:
  explicit MemoryDevice(MemoryBoard& board) : board_(board) {
    info_.vendor_id = kDcttechVendorId;
    info_.product_id = kDcttechProductId;
    info_.product = "USBRelay" + std::to_string(board.channels);
    info_.port_path = "1-" + board.id;
  }
  const UsbDeviceInfo& info() const override { return info_; }
  bool connected() const override { return true; }
  MemoryBoard& board() { return board_; }

 private:
  MemoryBoard& board_;
  UsbDeviceInfo info_;
};

// Completes every transfer at once: all submissions of a batch get stamps before any completion,
// as with real asynchronous submission.
class MemoryTransport : public UsbTransport {
 public:
  std::vector<UsbDeviceInfo> List(const UsbMatch&) override { return listed; }
  std::unique_ptr<UsbDevice> Open(const UsbDeviceInfo&, int) override { return nullptr; }
  UsbDevice* FindOpen(const UsbDeviceInfo&) override { return nullptr; }
  std::unique_ptr<UsbDevice> OpenBoard(MemoryBoard& board) {
    return std::make_unique<MemoryDevice>(board);
  }

  void Run(std::vector<UsbTransfer>& transfers) override {
    for (auto& t : transfers) t.submit_ns = ++clock_;
    for (auto& t : transfers) {
      MemoryBoard& board = static_cast<MemoryDevice*>(t.device)->board();
      t.complete_ns = ++clock_;
      t.error = nullptr;
      if (!t.in) {
        if (board.fail_switches_with != 0) {
          t.error = std::make_exception_ptr(
              DeviceError(t.what, board.fail_switches_with, "LIBUSB_ERROR_X", "scripted"));
          t.complete_ns = 0;
          continue;
        }
        RelayReport report{};
        std::copy(t.data.begin(), t.data.end(), report.begin());
        const RelaySwitch command = DecodeRelaySwitch(report);
        board.switches.push_back(command);
        board.mask = ExpectedRelayMask(board.mask, command, board.channels) | board.stuck_on;
      } else {
        const RelayReport state = EncodeRelayState(board.id, board.mask);
        t.data.assign(state.begin(), state.end());
      }
    }
  }

  std::vector<UsbDeviceInfo> listed;  // what List reports

 private:
  std::int64_t clock_ = 0;
};

class RelayTriggerTest : public ::testing::Test {
 protected:
  std::unique_ptr<RelayBoard> Open(MemoryBoard& board, MemoryTransport& transport) {
    return std::make_unique<RelayBoard>(transport, transport.OpenBoard(board), board.channels);
  }
  MemoryTransport transport_;
  MemoryBoard a_{"AAAAA"}, b_{"BBBBB"};
};

TEST_F(RelayTriggerTest, TwoBoardsAreSubmittedTogetherAndTheirSkewMeasured) {
  auto a = Open(a_, transport_);
  auto b = Open(b_, transport_);
  RelayTrigger trigger({{"left", a.get(), 1}, {"right", b.get(), 2}}, {1});
  const FireResult fired = trigger.Fire();
  fired.Check();
  ASSERT_EQ(fired.events.size(), 2u);
  // The state reads at opening took counts 1..4; then both submissions (5, 6) came before both
  // completions (7, 8).
  EXPECT_EQ(fired.events[0].submit_ns, 5);
  EXPECT_EQ(fired.events[1].submit_ns, 6);
  EXPECT_EQ(fired.events[0].complete_ns, 7);
  EXPECT_EQ(fired.events[1].complete_ns, 8);
  EXPECT_EQ(fired.skew_ns, 1);
  EXPECT_EQ(fired.submit_spread_ns, 1);
  EXPECT_THAT(a_.switches,
              ElementsAre(RelaySwitch{RelayCommand::kOn, 1}, RelaySwitch{RelayCommand::kOff, 1}));
  EXPECT_EQ(b_.mask, 0);
}

TEST_F(RelayTriggerTest, AFailedBoardDoesNotStopTheOtherAndEverythingIsReleased) {
  auto a = Open(a_, transport_);
  auto b = Open(b_, transport_);
  RelayTrigger trigger({{"left", a.get(), 1}, {"right", b.get(), 1}}, {1});
  a_.fail_switches_with = static_cast<int>(UsbErrorCode::kIo);
  const FireResult fired = trigger.Fire();
  ASSERT_TRUE(fired.error);
  ASSERT_EQ(fired.events.size(), 1u);  // only the right camera exposed
  EXPECT_EQ(fired.events[0].camera, "right");
  EXPECT_THAT(b_.switches,
              ElementsAre(RelaySwitch{RelayCommand::kOn, 1}, RelaySwitch{RelayCommand::kOff, 1}));
}

TEST_F(RelayTriggerTest, ARelayThatDoesNotReleaseIsAMismatch) {
  auto a = Open(a_, transport_);
  RelayTrigger trigger({{"left", a.get(), 2}}, {1});
  a_.stuck_on = 0x02;
  const FireResult fired = trigger.Fire();
  ASSERT_EQ(fired.events.size(), 1u);
  EXPECT_EQ(fired.events[0].readback, ReadBack::kOk);  // it did switch on
  try {
    fired.Check();
    ADD_FAILURE() << "no mismatch";
  } catch (const RelayMismatchError& e) {
    EXPECT_THAT(e.what(), HasSubstr("switching off"));
    EXPECT_EQ(e.actual_mask(), 0x02);
  }
}

TEST_F(RelayTriggerTest, RejectsBadConfigurations) {
  auto a = Open(a_, transport_);
  MemoryTransport other;
  MemoryBoard c{"CCCCC"};
  auto on_other = Open(c, other);
  EXPECT_THROW(RelayTrigger({}, {}), InvalidArgumentError);
  EXPECT_THROW(RelayTrigger({{"left", a.get(), 3}}), InvalidArgumentError);  // 2-relay board
  EXPECT_THROW(RelayTrigger({{"left", a.get(), 1}, {"right", a.get(), 1}}), InvalidArgumentError);
  EXPECT_THROW(RelayTrigger({{"left", a.get(), 1}, {"right", on_other.get(), 1}}),
               InvalidArgumentError);
  EXPECT_THROW(RelayTrigger({{"a\tb", a.get(), 1}}), InvalidArgumentError);
  EXPECT_THROW(RelayTrigger({{"left", nullptr, 1}}), InvalidArgumentError);
  EXPECT_THROW(RelayTrigger({{"left", a.get(), 1}}, {0}), InvalidArgumentError);
}

TEST_F(RelayTriggerTest, ABoardWithoutPermissionIsAccessDenied) {
  UsbDeviceInfo denied;
  denied.vendor_id = kDcttechVendorId;
  denied.product_id = kDcttechProductId;
  denied.bus = 1;
  denied.port_path = "1-4";
  denied.open_error = static_cast<int>(UsbErrorCode::kAccess);
  denied.open_error_text = "LIBUSB_ERROR_ACCESS: Access denied (insufficient permissions)";
  transport_.listed.push_back(denied);

  const auto boards = FindRelayBoards(transport_);
  ASSERT_EQ(boards.size(), 1u);
  EXPECT_TRUE(boards[0].board_id.empty());
  try {
    OpenRelayBoard(transport_, {});
    ADD_FAILURE() << "no error";
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kAccess));
    EXPECT_EQ(e.code_name(), "LIBUSB_ERROR_ACCESS");
    EXPECT_THAT(e.what(), HasSubstr("1-4"));
  }
  EXPECT_THAT(UdevRuleHint(), HasSubstr("ATTRS{idVendor}==\"16c0\""));
}

}  // namespace
}  // namespace rtcal::capture
