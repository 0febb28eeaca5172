#include "rtcal/core/progress.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rtcal {
namespace {

TEST(Reporter, DefaultDiscardsAndContinues) {
  const Reporter reporter;
  reporter.Log(LogLevel::kWarning, "nobody listens");
  EXPECT_EQ(reporter.Report({"stage", 1, 10, ""}), ProgressAction::kContinue);
}

TEST(Reporter, ForwardsLogMessagesWithLevel) {
  Reporter reporter;
  std::vector<std::string> seen;
  reporter.OnLog([&](LogLevel level, std::string_view text) {
    seen.push_back(std::string(LogLevelName(level)) + ":" + std::string(text));
  });
  reporter.Log(LogLevel::kInfo, "relative orientation");
  reporter.Log(LogLevel::kWarning, "point 23 flagged");
  EXPECT_EQ(seen,
            (std::vector<std::string>{"info:relative orientation", "warning:point 23 flagged"}));
}

TEST(Reporter, ProgressCallbackCanCancel) {
  Reporter reporter;
  std::vector<std::int64_t> steps;
  reporter.OnProgress([&](const Progress& p) {
    steps.push_back(p.done);
    return p.done >= 3 ? ProgressAction::kCancel : ProgressAction::kContinue;
  });
  int completed = 0;
  for (int i = 1; i <= 10; ++i) {
    ++completed;
    if (reporter.Report({"monte carlo", i, 10, ""}) == ProgressAction::kCancel) break;
  }
  EXPECT_EQ(completed, 3);
  EXPECT_EQ(steps, (std::vector<std::int64_t>{1, 2, 3}));
}

TEST(Reporter, RemovingCallbackRestoresDefault) {
  Reporter reporter;
  int calls = 0;
  reporter.OnProgress([&](const Progress&) {
    ++calls;
    return ProgressAction::kCancel;
  });
  EXPECT_EQ(reporter.Report({}), ProgressAction::kCancel);
  reporter.OnProgress({});
  EXPECT_EQ(reporter.Report({}), ProgressAction::kContinue);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace rtcal
