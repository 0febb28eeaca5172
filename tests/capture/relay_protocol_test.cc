// The dcttech relay protocol's bytes, with no USB at all.

#include "rtcal/capture/relay_protocol.h"

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

namespace rtcal::capture {
namespace {

TEST(RelayProtocol, EncodesTheFourCommands) {
  EXPECT_EQ(EncodeRelaySwitch(RelayCommand::kOn, 1), (RelayReport{0xFF, 1, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(EncodeRelaySwitch(RelayCommand::kOff, 8), (RelayReport{0xFD, 8, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(EncodeRelaySwitch(RelayCommand::kAllOn), (RelayReport{0xFE, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(EncodeRelaySwitch(RelayCommand::kAllOff, 5), (RelayReport{0xFC, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(RelayProtocol, RejectsRelaysOutsideOneToEight) {
  EXPECT_THROW(EncodeRelaySwitch(RelayCommand::kOn, 0), InvalidArgumentError);
  EXPECT_THROW(EncodeRelaySwitch(RelayCommand::kOff, 9), InvalidArgumentError);
  EXPECT_THROW(DecodeRelaySwitch({0xFF, 0, 0, 0, 0, 0, 0, 0}), InvalidArgumentError);
  EXPECT_THROW(DecodeRelaySwitch({0x12, 1, 0, 0, 0, 0, 0, 0}), InvalidArgumentError);
  EXPECT_THROW(RelayBit(9), InvalidArgumentError);
}

TEST(RelayProtocol, SwitchRoundTripsForEveryRelay) {
  for (int relay = 1; relay <= kRelayMaxChannels; ++relay) {
    for (RelayCommand command : {RelayCommand::kOn, RelayCommand::kOff}) {
      const RelaySwitch decoded = DecodeRelaySwitch(EncodeRelaySwitch(command, relay));
      EXPECT_EQ(decoded.command, command);
      EXPECT_EQ(decoded.relay, relay);
    }
  }
  EXPECT_EQ(DecodeRelaySwitch(EncodeRelaySwitch(RelayCommand::kAllOn)).command,
            RelayCommand::kAllOn);
  EXPECT_EQ(DecodeRelaySwitch(EncodeRelaySwitch(RelayCommand::kAllOff)).relay, 0);
}

TEST(RelayProtocol, DecodesTheStateReport) {
  const std::uint8_t reply[8] = {'B', 'I', 'T', 'F', 'T', 0, 0, 0x05};
  const RelayState state = DecodeRelayState(reply, sizeof(reply));
  EXPECT_EQ(state.board_id, "BITFT");
  EXPECT_EQ(state.mask, 0x05);
  EXPECT_THROW(DecodeRelayState(reply, 7), InvalidArgumentError);
  EXPECT_THROW(DecodeRelayState(nullptr, 8), InvalidArgumentError);
  const RelayReport encoded = EncodeRelayState("BITFT", 0x05);
  EXPECT_EQ(DecodeRelayState(encoded.data(), encoded.size()).board_id, "BITFT");
  EXPECT_THROW(EncodeRelayState("TOOLONG", 0), InvalidArgumentError);
}

TEST(RelayProtocol, ExpectedMaskFollowsEachCommand) {
  EXPECT_EQ(ExpectedRelayMask(0x00, {RelayCommand::kOn, 3}, 4), 0x04);
  EXPECT_EQ(ExpectedRelayMask(0x05, {RelayCommand::kOff, 1}, 4), 0x04);
  EXPECT_EQ(ExpectedRelayMask(0x01, {RelayCommand::kAllOn, 0}, 2), 0x03);
  EXPECT_EQ(ExpectedRelayMask(0x03, {RelayCommand::kAllOff, 0}, 2), 0x00);
  EXPECT_EQ(AllRelaysMask(8), 0xFF);
  EXPECT_EQ(AllRelaysMask(1), 0x01);
  EXPECT_THROW(AllRelaysMask(0), InvalidArgumentError);
}

TEST(RelayProtocol, RequestSetupsMatchTheHidFeatureReports) {
  EXPECT_EQ(kRelaySetReport.request_type, 0x20);
  EXPECT_EQ(kRelaySetReport.request, 0x09);
  EXPECT_EQ(kRelaySetReport.value, 0x0300);
  EXPECT_EQ(kRelayGetReport.request_type, 0xA0);
  EXPECT_EQ(kRelayGetReport.request, 0x01);
  EXPECT_EQ(kRelayGetReport.value, 0x0300);
}

TEST(RelayProtocol, ChannelsComeFromTheProductString) {
  EXPECT_EQ(RelayChannelsFromProduct("USBRelay1"), 1);
  EXPECT_EQ(RelayChannelsFromProduct("USBRelay8"), 8);
  EXPECT_EQ(RelayChannelsFromProduct("USBRelay9"), 0);
  EXPECT_EQ(RelayChannelsFromProduct("USBRelay"), 0);
  EXPECT_EQ(RelayChannelsFromProduct("USBRelay22"), 0);
  EXPECT_EQ(RelayChannelsFromProduct("SomeGadget"), 0);
}

TEST(RelayProtocol, MaskText) {
  EXPECT_EQ(RelayMaskText(0), "no relay");
  EXPECT_EQ(RelayMaskText(0x04), "relay 3");
  EXPECT_EQ(RelayMaskText(0x05), "relays 1, 3");
}

}  // namespace
}  // namespace rtcal::capture
