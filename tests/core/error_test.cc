#include "rtcal/core/error.h"

#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rtcal {
namespace {

using ::testing::HasSubstr;
using ::testing::StrEq;

TEST(InputLocation, ListsOnlyKnownParts) {
  EXPECT_EQ(InputLocation{}.ToString(), "");
  EXPECT_EQ((InputLocation{"calib/cameras/wild-p30.yaml", 4, 0, ""}.ToString()),
            "calib/cameras/wild-p30.yaml: line 4");
  EXPECT_EQ((InputLocation{"a.tsv", 12, 3, "z_mm"}.ToString()),
            "a.tsv: line 12, column 3, field z_mm");
  EXPECT_EQ((InputLocation{"", 0, 0, "cameras[0].c_mm"}.ToString()), "field cameras[0].c_mm");
  EXPECT_EQ((InputLocation{"p.yaml", 0, 0, ""}.ToString()), "p.yaml");
}

TEST(InputError, MessageNamesProblemAndLocation) {
  const InputError error("principal distance must be > 0 mm, got -165",
                         InputLocation{"calib/cameras/wild-p30.yaml", 4, 0, "c_mm"});
  EXPECT_THAT(error.what(), StrEq("principal distance must be > 0 mm, got -165 "
                                  "(calib/cameras/wild-p30.yaml: line 4, field c_mm)"));
  EXPECT_EQ(error.problem(), "principal distance must be > 0 mm, got -165");
  EXPECT_EQ(error.location().line, 4);
  EXPECT_EQ(error.kind(), ErrorKind::kInput);
}

TEST(InputError, WithoutLocationIsJustTheProblem) {
  const InputError error("empty file", InputLocation{});
  EXPECT_STREQ(error.what(), "empty file");
}

TEST(InvalidArgumentError, SaysParameterExpectationAndValue) {
  const InvalidArgumentError error("sigma_mm", "> 0", "-0.02");
  EXPECT_STREQ(error.what(), "sigma_mm must be > 0, got -0.02");
  EXPECT_EQ(error.kind(), ErrorKind::kInvalidArgument);
}

TEST(DeviceError, CarriesLibraryCodeNameAndText) {
  const DeviceError error("libusb_open(16c0:05df)", -3, "LIBUSB_ERROR_ACCESS",
                          "Access denied (insufficient permissions)");
  EXPECT_STREQ(error.what(),
               "libusb_open(16c0:05df): LIBUSB_ERROR_ACCESS (-3): Access denied (insufficient "
               "permissions)");
  EXPECT_EQ(error.code(), -3);
  EXPECT_EQ(error.code_name(), "LIBUSB_ERROR_ACCESS");
  EXPECT_EQ(error.kind(), ErrorKind::kDevice);

  const DeviceError mismatch("relay 2 read back off after switching on");
  EXPECT_EQ(mismatch.code(), 0);
  EXPECT_TRUE(mismatch.code_name().empty());
}

// Every subclass is an rtcal::Error of its own kind, so that one catch handles all and kind()
// tells them apart.
template <typename E>
void ExpectCaughtAsError(const E& thrown, ErrorKind kind) {
  try {
    throw thrown;
  } catch (const Error& caught) {
    EXPECT_EQ(caught.kind(), kind);
    EXPECT_STREQ(caught.what(), thrown.what());
    return;
  }
  ADD_FAILURE() << "not caught as rtcal::Error";
}

TEST(Error, EverySubclassIsCaughtAsErrorWithItsKind) {
  ExpectCaughtAsError(InvalidArgumentError("x"), ErrorKind::kInvalidArgument);
  ExpectCaughtAsError(InputError("x", {}), ErrorKind::kInput);
  ExpectCaughtAsError(GeometryError("collinear points"), ErrorKind::kGeometry);
  ExpectCaughtAsError(SolveError("diverged"), ErrorKind::kSolve);
  ExpectCaughtAsError(DeviceError("unplugged"), ErrorKind::kDevice);
  ExpectCaughtAsError(InternalError("bug"), ErrorKind::kInternal);
}

TEST(Error, IsAStdRuntimeError) {
  try {
    throw GeometryError("three points are collinear");
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("collinear"));
  }
}

// A message quotes what an input held. What it cannot print safely reads \xNN: a NUL (it would
// cut what() short), a carriage return or an escape sequence (they rewrite a terminal), bytes that
// are not UTF-8 (a lone continuation byte, an overlong form, a surrogate, a cut sequence). Newline,
// tab and valid UTF-8 stay as they are.
TEST(Error, MessageShowsUnprintableBytesAsEscapes) {
  const std::string found("a\0b\r\x1b[2J\x7f", 9);
  const InputError e("unknown id '" + found + "'", {"f.csv", 3, 1, "id"});
  EXPECT_THAT(e.what(),
              StrEq(R"(unknown id 'a\x00b\x0D\x1B[2J\x7F' (f.csv: line 3, column 1, field id))"));
  EXPECT_THAT(Error(ErrorKind::kInput, "µm ±3 → ok\n\tnext").what(), StrEq("µm ±3 → ok\n\tnext"));
  EXPECT_THAT(
      Error(ErrorKind::kInput, "\x80|\xC0\xAF|\xED\xA0\x80|\xF4\x90\x80\x80|\xE2\x82").what(),
      StrEq(R"(\x80|\xC0\xAF|\xED\xA0\x80|\xF4\x90\x80\x80|\xE2\x82)"));
  EXPECT_THAT(Error(ErrorKind::kInput, "\xF0\x9F\x93\x90").what(), StrEq("\xF0\x9F\x93\x90"));
}

TEST(ErrorKindName, IsDistinctForEveryKind) {
  const ErrorKind kinds[] = {ErrorKind::kInvalidArgument, ErrorKind::kInput,  ErrorKind::kGeometry,
                             ErrorKind::kSolve,           ErrorKind::kDevice, ErrorKind::kInternal};
  std::set<std::string> names;
  for (ErrorKind kind : kinds) names.insert(ErrorKindName(kind));
  EXPECT_EQ(names.size(), std::size(kinds));
  EXPECT_EQ(names.count("unknown"), 0u);
}

}  // namespace
}  // namespace rtcal
