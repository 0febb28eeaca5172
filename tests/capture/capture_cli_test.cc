// The rtcal_capture command line against umockdev-emulated boards: exit codes and messages.

#include "capture_cli.h"

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rtcal/capture/exposure_log.h"

#include "exit_codes.h"
#include "umockdev_relay.h"

namespace rtcal::app {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class CaptureCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/rtcal-cli-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  int Run(std::vector<std::string> args) {
    args.insert(args.begin(), "rtcal_capture");
    out_.str("");
    err_.str("");
    return RunCaptureCli(args, out_, err_);
  }
  std::string Log() const { return dir_ + "/exposures.tsv"; }

  capture::testing::UmockdevBench bench_;
  std::ostringstream out_, err_;
  std::string dir_;
};

TEST_F(CaptureCli, ListsBoards) {
  bench_.AddRelayBoard("USBRelay2", "AAAAA", 2);
  bench_.AddRelayBoard("USBRelay8", "BBBBB", 8);
  EXPECT_EQ(Run({"list"}), kExitSuccess) << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("AAAAA"));
  EXPECT_THAT(out_.str(), HasSubstr("USBRelay8"));
}

TEST_F(CaptureCli, NoDeviceIsADeviceErrorWithAdvice) {
  EXPECT_EQ(Run({"list"}), kExitDeviceError);
  EXPECT_THAT(err_.str(), HasSubstr("no dcttech relay board"));
  EXPECT_EQ(Run({"fire", "-c", "left=1", "--log", Log()}), kExitDeviceError);
  EXPECT_THAT(err_.str(), HasSubstr("plug one in"));
}

TEST_F(CaptureCli, FiresOnceAndLogs) {
  bench_.AddRelayBoard("USBRelay2", "BITFT", 2);
  EXPECT_EQ(Run({"fire", "-c", "left=BITFT:2", "--pulse-ms", "1", "--log", Log()}), kExitSuccess)
      << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("exposure 1: img0001-left"));
  EXPECT_EQ(capture::ReadExposureLog(Log()).records.size(), 1u);
}

TEST_F(CaptureCli, FiresAStereoPair) {
  bench_.AddRelayBoard("USBRelay2", "BITFT", 2);
  EXPECT_EQ(Run({"stereo", "-b", "BITFT", "-c", "left=1", "-c", "right=2", "--pulse-ms", "1",
                 "--log", Log()}),
            kExitSuccess)
      << err_.str();
  EXPECT_THAT(out_.str(), HasSubstr("host-side skew"));
  EXPECT_EQ(capture::ReadExposureLog(Log()).records.size(), 2u);
  EXPECT_EQ(Run({"log", Log()}), kExitSuccess);
  EXPECT_THAT(out_.str(), HasSubstr("exposure 1: img0001-left"));
  EXPECT_EQ(Run({"stereo", "-c", "left=1", "--log", Log()}), kExitUsage);
}

TEST_F(CaptureCli, ABoardNamedByOneCameraAndImpliedByAnotherIsOpenedOnce) {
  bench_.AddRelayBoard("USBRelay2", "BITFT", 2);
  EXPECT_EQ(Run({"stereo", "-c", "left=BITFT:1", "-c", "right=2", "--pulse-ms", "1", "--verbose",
                 "--log", Log()}),
            kExitSuccess)
      << err_.str();
  const std::string err = err_.str();
  const auto first = err.find("opened");
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find("opened", first + 1), std::string::npos) << err;
  EXPECT_EQ(capture::ReadExposureLog(Log()).records.size(), 2u);
}

TEST_F(CaptureCli, UnplugMidSequenceSaysHowFarItGot) {
  auto& board = bench_.AddRelayBoard("USBRelay1", "UNPLG", 1);
  board.SetUnplugAfterSwitches(4 * 2);  // four fires (on and off each), then pulled out
  const int code = Run({"sequence", "-n", "5", "-c", "left=1", "--pulse-ms", "1", "--log", Log()});
  EXPECT_EQ(code, kExitDeviceError);
  EXPECT_THAT(err_.str(), HasSubstr("unplugged"));
  EXPECT_THAT(err_.str(), HasSubstr("after 4 of 5"));
  EXPECT_EQ(capture::ReadExposureLog(Log()).records.size(), 4u);
}

TEST_F(CaptureCli, TimeoutIsExplained) {
  auto& board = bench_.AddRelayBoard("USBRelay1", "HANGS", 1);
  board.SetHangSwitches(true);
  EXPECT_EQ(Run({"fire", "--timeout-ms", "50", "-c", "left=1", "--log", Log()}), kExitDeviceError);
  EXPECT_THAT(err_.str(), HasSubstr("LIBUSB_ERROR_TIMEOUT"));
  EXPECT_THAT(err_.str(), HasSubstr("did not answer within 50 ms"));
  EXPECT_THAT(err_.str(), Not(HasSubstr("cut off")));
}

TEST_F(CaptureCli, BadCameraIsAUsageError) {
  EXPECT_EQ(Run({"fire", "-c", "left", "--log", Log()}), kExitUsage);
  EXPECT_THAT(err_.str(), HasSubstr("NAME=BOARD:RELAY"));
  EXPECT_EQ(Run({"fire", "-c", "left=9", "--log", Log()}), kExitUsage);
}

}  // namespace
}  // namespace rtcal::app
