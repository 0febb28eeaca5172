#include "run_guarded.h"

#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rtcal/core/error.h"

#include "exit_codes.h"

namespace rtcal::app {
namespace {

template <typename Thrower>
int ExitCodeOf(Thrower thrower, std::string* message = nullptr) {
  std::ostringstream err;
  const int code = RunGuarded(
      "rtcal_ba",
      [&]() -> int {
        thrower();
        return kExitSuccess;
      },
      err);
  if (message) *message = err.str();
  return code;
}

TEST(RunGuarded, PassesThroughTheCommandsOwnCode) {
  std::ostringstream err;
  EXPECT_EQ(RunGuarded(
                "rtcal_ba", [] { return 0; }, err),
            kExitSuccess);
  EXPECT_EQ(RunGuarded(
                "rtcal_ba", [] { return kExitUsage; }, err),
            kExitUsage);
  EXPECT_TRUE(err.str().empty());
}

TEST(RunGuarded, MapsEveryErrorKindToItsDocumentedCode) {
  EXPECT_EQ(ExitCodeOf([] { throw InputError("bad", {"p.yaml", 3, 0, ""}); }), kExitBadInput);
  EXPECT_EQ(ExitCodeOf([] { throw InvalidArgumentError("sigma", "> 0", "-1"); }), kExitBadInput);
  EXPECT_EQ(ExitCodeOf([] { throw GeometryError("collinear"); }), kExitSolveFailed);
  EXPECT_EQ(ExitCodeOf([] { throw SolveError("diverged"); }), kExitSolveFailed);
  EXPECT_EQ(ExitCodeOf([] { throw DeviceError("unplugged"); }), kExitDeviceError);
  EXPECT_EQ(
      ExitCodeOf([] { throw OutputError("cannot write output (write: No space left)", "out"); }),
      kExitBadInput);
  EXPECT_EQ(ExitCodeOf([] { throw InternalError("bug"); }), kExitInternalError);
  EXPECT_EQ(ExitCodeOf([] { throw std::logic_error("oops"); }), kExitInternalError);
  EXPECT_EQ(ExitCodeOf([] { throw 42; }), kExitInternalError);
}

TEST(RunGuarded, PrintsOneLineNamingKindAndMessage) {
  std::string message;
  ExitCodeOf([] { throw InputError("missing field c_mm", {"wild-p30.yaml", 4, 0, ""}); }, &message);
  EXPECT_EQ(message, "rtcal_ba: input error: missing field c_mm (wild-p30.yaml: line 4)\n");
}

TEST(ExitCodes, AreDistinct) {
  const int codes[] = {kExitSuccess,     kExitUsage,       kExitBadInput,
                       kExitSolveFailed, kExitDeviceError, kExitInternalError};
  for (size_t i = 0; i < std::size(codes); ++i)
    for (size_t j = i + 1; j < std::size(codes); ++j) EXPECT_NE(codes[i], codes[j]);
}

}  // namespace
}  // namespace rtcal::app
