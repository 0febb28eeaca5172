// The real libusb code path (rtcal's LibusbTransport, libusb itself, usbfs ioctls) against
// emulated dcttech boards under umockdev. No hardware; no timing assertions, only orderings.

#include <cstdio>
#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "rtcal/capture/exposure_log.h"
#include "rtcal/capture/exposure_sequence.h"
#include "rtcal/capture/exposure_trigger.h"
#include "rtcal/capture/libusb_transport.h"
#include "rtcal/capture/relay_board.h"
#include "rtcal/capture/usb_transport.h"
#include "rtcal/core/error.h"

#include "umockdev_relay.h"

namespace rtcal::capture {
namespace {

using ::testing::ElementsAre;
using testing::FakeRelayBoard;
using ::testing::HasSubstr;
using testing::UmockdevBench;

constexpr std::int64_t kPulseUs = 1000;  // short: the emulated relays need no operate time

RelaySwitch On(int relay) { return {RelayCommand::kOn, relay}; }
RelaySwitch Off(int relay) { return {RelayCommand::kOff, relay}; }
RelaySwitch AllOn() { return {RelayCommand::kAllOn, 0}; }
RelaySwitch AllOff() { return {RelayCommand::kAllOff, 0}; }

// Runs `f`, expecting a DeviceError, and returns it.
template <typename F>
DeviceError ExpectDeviceError(F&& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    return e;
  }
  ADD_FAILURE() << "no DeviceError thrown";
  return DeviceError("none");
}

std::string Counter4(std::int64_t counter) {
  char text[32];
  std::snprintf(text, sizeof(text), "%04lld", static_cast<long long>(counter));
  return text;
}

DeviceError ErrorOf(const FireResult& fired) {
  return ExpectDeviceError([&] { fired.Check(); });
}

class LibusbRelay : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/rtcal-capture-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    transport_.reset();
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  // After the boards are added: libusb must see them at its first enumeration.
  UsbTransport& Start() {
    transport_ = OpenLibusbTransport({}, reporter_);
    return *transport_;
  }
  std::string LogPath() const { return dir_ + "/exposures.tsv"; }

  UmockdevBench bench_;
  Reporter reporter_;
  std::unique_ptr<UsbTransport> transport_;
  std::string dir_;
};

TEST_F(LibusbRelay, EnumeratesAndSelectsByProductStringAndBoardId) {
  bench_.AddRelayBoard("USBRelay2", "AAAAA", 2);
  bench_.AddOtherVusbDevice("SomeGadget");  // same shared V-USB id, not a relay board
  bench_.AddRelayBoard("USBRelay2", "BBBBB", 2);
  bench_.AddRelayBoard("USBRelay8", "CCCCC", 8);
  UsbTransport& transport = Start();

  const auto all = transport.List({kDcttechVendorId, kDcttechProductId, {}, {}});
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].manufacturer, "www.dcttech.com") << all[0].open_error_text;
  const auto gadgets = transport.List({kDcttechVendorId, kDcttechProductId, "SomeGadget", {}});
  ASSERT_EQ(gadgets.size(), 1u);

  const auto boards = FindRelayBoards(transport);
  ASSERT_EQ(boards.size(), 3u);
  std::vector<std::string> ids;
  for (const auto& b : boards) ids.push_back(b.board_id);
  EXPECT_THAT(ids, ::testing::UnorderedElementsAre("AAAAA", "BBBBB", "CCCCC"));

  auto b = OpenRelayBoard(transport, {"BBBBB", ""});
  EXPECT_EQ(b->board_id(), "BBBBB");
  EXPECT_EQ(b->channels(), 2);
  b.reset();
  auto c = OpenRelayBoard(transport, {"", "USBRelay8"});
  EXPECT_EQ(c->board_id(), "CCCCC");
  EXPECT_EQ(c->channels(), 8);
  c.reset();

  EXPECT_THROW(OpenRelayBoard(transport, {"", "USBRelay2"}), InvalidArgumentError);  // two match
  const DeviceError none = ExpectDeviceError([&] { OpenRelayBoard(transport, {"ZZZZZ", ""}); });
  EXPECT_EQ(none.code(), static_cast<int>(UsbErrorCode::kNotFound));
  EXPECT_THAT(none.what(), HasSubstr("AAAAA"));  // lists what it saw
}

TEST_F(LibusbRelay, NoBoardIsNotFound) {
  bench_.AddOtherVusbDevice("SomeGadget");
  UsbTransport& transport = Start();
  const DeviceError e = ExpectDeviceError([&] { OpenRelayBoard(transport, {}); });
  EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kNotFound));
  EXPECT_EQ(e.code_name(), "LIBUSB_ERROR_NOT_FOUND");
}

TEST_F(LibusbRelay, SingleFirePulsesOneChannelAndReadsBack) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "BITFT", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {"BITFT", ""});
  RelayTrigger trigger({{"left", board.get(), 2}}, {kPulseUs});

  const FireResult fired = trigger.Fire();
  fired.Check();
  ASSERT_EQ(fired.events.size(), 1u);
  const ExposureEvent& e = fired.events[0];
  EXPECT_EQ(e.camera, "left");
  EXPECT_EQ(e.device_id, "BITFT");
  EXPECT_EQ(e.channel, 2);
  EXPECT_EQ(e.readback, ReadBack::kOk);
  EXPECT_EQ(e.readback_mask, 0x02);
  EXPECT_GT(e.submit_ns, 0);
  EXPECT_LE(e.submit_ns, e.complete_ns);
  EXPECT_LT(e.complete_ns, e.release_ns);
  EXPECT_GT(e.realtime_ns, 0);
  EXPECT_THAT(fake.switches(), ElementsAre(On(2), Off(2)));
  EXPECT_EQ(fake.mask(), 0);
}

TEST_F(LibusbRelay, BoardSwitchVerifiesEachCommand) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay4", "QUADR", 4);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  EXPECT_EQ(board->Switch(RelayCommand::kOn, 3).mask, 0x04);
  EXPECT_EQ(board->Switch(RelayCommand::kAllOn).mask, 0x0F);
  EXPECT_EQ(board->Switch(RelayCommand::kOff, 1).mask, 0x0E);
  EXPECT_EQ(board->Switch(RelayCommand::kAllOff).mask, 0x00);
  EXPECT_THROW(board->Switch(RelayCommand::kOn, 5), InvalidArgumentError);
  EXPECT_EQ(fake.switches().size(), 4u);
}

TEST_F(LibusbRelay, StereoOnOneBoardIsOneCommand) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "STERE", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}, {"right", board.get(), 2}}, {kPulseUs});

  const FireResult fired = trigger.Fire();
  fired.Check();
  ASSERT_EQ(fired.events.size(), 2u);
  EXPECT_THAT(fake.switches(), ElementsAre(AllOn(), AllOff()));
  // One command: both cameras share its stamps exactly, no skew at all.
  EXPECT_EQ(fired.events[0].complete_ns, fired.events[1].complete_ns);
  EXPECT_EQ(fired.skew_ns, 0);
  EXPECT_EQ(fired.events[0].readback_mask, 0x03);
  EXPECT_EQ(fired.events[1].readback, ReadBack::kOk);
}

TEST_F(LibusbRelay, SomeRelaysOfABoardGoBackToBack) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay4", "QUADR", 4);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}, {"right", board.get(), 3}}, {kPulseUs});
  const FireResult fired = trigger.Fire();
  fired.Check();
  ASSERT_EQ(fired.events.size(), 2u);
  EXPECT_THAT(fake.switches(), ElementsAre(On(1), On(3), Off(1), Off(3)));
  EXPECT_EQ(fired.events[1].readback_mask, 0x05);
}

TEST_F(LibusbRelay, TwoBoardsFireByBackToBackAsyncTransfers) {
  FakeRelayBoard& left = bench_.AddRelayBoard("USBRelay1", "LEFT1", 1);
  FakeRelayBoard& right = bench_.AddRelayBoard("USBRelay1", "RIGHT", 1);
  UsbTransport& transport = Start();
  auto a = OpenRelayBoard(transport, {"LEFT1", ""});
  auto b = OpenRelayBoard(transport, {"RIGHT", ""});
  RelayTrigger trigger({{"left", a.get(), 1}, {"right", b.get(), 1}}, {kPulseUs});

  const FireResult fired = trigger.Fire();
  fired.Check();
  ASSERT_EQ(fired.events.size(), 2u);
  EXPECT_THAT(left.switches(), ElementsAre(On(1), Off(1)));
  EXPECT_THAT(right.switches(), ElementsAre(On(1), Off(1)));
  const ExposureEvent& l = fired.events[0];
  const ExposureEvent& r = fired.events[1];
  EXPECT_EQ(l.device_id, "LEFT1");
  EXPECT_EQ(r.device_id, "RIGHT");
  // Back to back and asynchronous: both were submitted before either completed.
  EXPECT_LT(l.submit_ns, r.submit_ns);
  EXPECT_LE(r.submit_ns, l.complete_ns);
  EXPECT_LE(r.submit_ns, r.complete_ns);
  EXPECT_EQ(fired.skew_ns,
            std::max(l.complete_ns, r.complete_ns) - std::min(l.complete_ns, r.complete_ns));
  RecordProperty("skew_ns", std::to_string(fired.skew_ns));
  RecordProperty("submit_spread_ns", std::to_string(fired.submit_spread_ns));
  std::printf("two-board host-side skew on emulated boards: %lld ns (submissions %lld ns apart)\n",
              static_cast<long long>(fired.skew_ns),
              static_cast<long long>(fired.submit_spread_ns));
}

TEST_F(LibusbRelay, SequenceTimestampsAreOrderedAndLogged) {
  bench_.AddRelayBoard("USBRelay2", "SEQNC", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}, {"right", board.get(), 2}}, {kPulseUs});
  auto log = ExposureLog::Open(LogPath());
  TriggerCalibration calibration;
  calibration.Set("left", {62'000'000, 3'000'000});

  SequenceOptions options;
  options.count = 4;
  options.interval_us = 2000;
  const SequenceSummary summary = RunSequence(trigger, log, calibration, options);
  EXPECT_EQ(summary.fires, 4);
  EXPECT_EQ(summary.records, 8);

  const auto listed = ReadExposureLog(LogPath());
  ASSERT_EQ(listed.records.size(), 8u);
  EXPECT_TRUE(listed.torn_lines.empty());
  std::int64_t previous_complete = 0;
  for (const auto& group : GroupByExposure(listed.records)) {
    ASSERT_EQ(group.second.size(), 2u);
    const ExposureRecord& left = group.second[0];
    EXPECT_EQ(left.image_id, "img" + Counter4(group.first) + "-left");
    EXPECT_LE(left.event.submit_ns, left.event.complete_ns);
    EXPECT_LT(previous_complete, left.event.complete_ns);  // increasing across the sequence
    previous_complete = left.event.complete_ns;
    EXPECT_TRUE(left.instant.calibrated);
    EXPECT_EQ(left.instant.mid_ns, left.event.complete_ns + 62'000'000);
    EXPECT_FALSE(group.second[1].instant.calibrated);
  }
  EXPECT_EQ(GroupByExposure(listed.records).begin()->first, 1);
}

TEST_F(LibusbRelay, StalledStateReadIsAPipeError) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "STALL", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}}, {kPulseUs});
  fake.SetStallStateReads(true);

  const FireResult fired = trigger.Fire();
  const DeviceError e = ErrorOf(fired);
  EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kPipe));
  EXPECT_EQ(e.code_name(), "LIBUSB_ERROR_PIPE");
  EXPECT_THAT(e.what(), HasSubstr("GET_REPORT"));
  // The switch-on was accepted, so the exposure happened; its read-back failed.
  ASSERT_EQ(fired.events.size(), 1u);
  EXPECT_EQ(fired.events[0].readback, ReadBack::kFailed);
  EXPECT_THAT(fake.switches(), ElementsAre(On(1), Off(1)));  // released all the same
}

TEST_F(LibusbRelay, TransferThatNeverCompletesTimesOut) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "HANGS", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {}, {/*timeout_ms=*/50});
  RelayTrigger trigger({{"left", board.get(), 1}}, {kPulseUs});
  fake.SetHangSwitches(true);

  const FireResult fired = trigger.Fire();
  const DeviceError e = ErrorOf(fired);
  EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kTimeout));
  EXPECT_EQ(e.code_name(), "LIBUSB_ERROR_TIMEOUT");
  EXPECT_THAT(e.what(), HasSubstr("timeout 50 ms"));
  EXPECT_TRUE(fired.events.empty());  // never accepted: not reported as taken
  EXPECT_GE(fake.discards(), 1);      // libusb cancelled the URB
}

TEST_F(LibusbRelay, InterruptTransferTimesOut) {
  bench_.AddRelayBoard("USBRelay1", "INTRP", 1);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  UsbTransfer t = UsbTransfer::Interrupt(board->device(), 0x81, {}, 8, 30, "interrupt IN");
  const DeviceError e = ExpectDeviceError([&] { transport.RunOne(t); });
  EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kTimeout));
  EXPECT_GT(t.submit_ns, 0);
}

TEST_F(LibusbRelay, MalformedTransferIsRejected) {
  bench_.AddRelayBoard("USBRelay1", "BADTR", 1);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  UsbTransfer t = board->StateTransfer();
  t.timeout_ms = 0;
  EXPECT_THROW(transport.RunOne(t), InvalidArgumentError);
  UsbTransfer none;
  EXPECT_THROW(transport.RunOne(none), InvalidArgumentError);
}

TEST_F(LibusbRelay, ReadBackMismatchIsReportedAndLogged) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "STUCK", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}, {"right", board.get(), 2}}, {kPulseUs});
  auto log = ExposureLog::Open(LogPath());
  fake.SetStuckRelay(2);

  SequenceOptions options;
  options.count = 3;
  try {
    RunSequence(trigger, log, {}, options);
    ADD_FAILURE() << "no mismatch reported";
  } catch (const RelayMismatchError& e) {
    EXPECT_EQ(e.expected_mask(), 0x03);
    EXPECT_EQ(e.actual_mask(), 0x01);
    EXPECT_THAT(e.what(), HasSubstr("STUCK"));
  }
  const auto listed = ReadExposureLog(LogPath());
  ASSERT_EQ(listed.records.size(), 2u);  // the first fire: both commands were accepted
  EXPECT_EQ(listed.records[0].event.readback, ReadBack::kOk);
  EXPECT_EQ(listed.records[1].event.readback, ReadBack::kMismatch);
  EXPECT_EQ(listed.records[1].event.readback_mask, 0x01);
}

TEST_F(LibusbRelay, UnplugMidSequenceKeepsEveryExposureTaken) {
  FakeRelayBoard& fake = bench_.AddRelayBoard("USBRelay2", "UNPLG", 2);
  UsbTransport& transport = Start();
  auto board = OpenRelayBoard(transport, {});
  RelayTrigger trigger({{"left", board.get(), 1}}, {kPulseUs});
  auto log = ExposureLog::Open(LogPath());

  Reporter reporter;
  reporter.OnProgress([&](const Progress& p) {
    if (p.done == 3) bench_.Unplug(fake);
    return ProgressAction::kContinue;
  });
  SequenceOptions options;
  options.count = 6;
  const DeviceError e =
      ExpectDeviceError([&] { RunSequence(trigger, log, {}, options, reporter); });
  EXPECT_EQ(e.code(), static_cast<int>(UsbErrorCode::kNoDevice)) << e.what();
  EXPECT_EQ(e.code_name(), "LIBUSB_ERROR_NO_DEVICE");
  EXPECT_FALSE(board->device().connected());

  const auto listed = ReadExposureLog(LogPath());
  ASSERT_EQ(listed.records.size(), 3u);
  EXPECT_EQ(listed.records.back().counter, 3);
  // A later fire fails at once, without touching the bus.
  const FireResult again = trigger.Fire();
  EXPECT_EQ(ErrorOf(again).code(), static_cast<int>(UsbErrorCode::kNoDevice));
}

}  // namespace
}  // namespace rtcal::capture
