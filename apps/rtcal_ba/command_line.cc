#include "command_line.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

namespace rtcal::app {
namespace {

using Clock = std::chrono::steady_clock;

// The state StderrReporter's two callbacks share: where the last progress line stands.
class StderrProgress {
 public:
  StderrProgress() : start_(Clock::now()), terminal_(::isatty(STDERR_FILENO) == 1) {}
  ~StderrProgress() { EndStage(); }
  StderrProgress(const StderrProgress&) = delete;
  StderrProgress& operator=(const StderrProgress&) = delete;

  void Log(LogLevel level, std::string_view text) {
    if (level == LogLevel::kDebug) return;
    EndStage();
    std::fprintf(stderr, "%s%.*s\n", level == LogLevel::kWarning ? "warning: " : "",
                 static_cast<int>(text.size()), text.data());
  }

  void Report(const Progress& p) {
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string line = fmt::format("  {:>8.1f} s  {} {}", seconds, p.stage, p.done);
    if (p.total > 0) line += fmt::format("/{}", p.total);
    if (!p.message.empty()) line += fmt::format(": {}", p.message);
    if (p.stage != stage_) {
      EndStage();
      stage_ = std::string(p.stage);
      Show(line, seconds);
    } else if (terminal_ || seconds - shown_s_ >= 0.5 || (p.total > 0 && p.done == p.total)) {
      Show(line, seconds);
    } else {
      pending_ = std::move(line);  // shown when the stage ends: its last report
    }
  }

 private:
  void Show(const std::string& line, double seconds) {
    if (terminal_) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());  // back to column 1, erase, rewrite
      std::fflush(stderr);
      open_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    pending_.clear();
    shown_s_ = seconds;
  }

  void EndStage() {
    if (!pending_.empty()) std::fprintf(stderr, "%s\n", pending_.c_str());
    if (open_) std::fputc('\n', stderr);
    pending_.clear();
    open_ = false;
    stage_.clear();
  }

  Clock::time_point start_;
  bool terminal_;
  bool open_ = false;  // a terminal line without its newline yet
  std::string stage_;
  std::string pending_;
  double shown_s_ = 0.0;
};

}  // namespace

Reporter StderrReporter(bool quiet, std::string_view told_by_log) {
  Reporter reporter;
  if (quiet) return reporter;
  auto state = std::make_shared<StderrProgress>();
  reporter.OnLog([state](LogLevel level, std::string_view text) { state->Log(level, text); });
  reporter.OnProgress([state, told_by_log = std::string(told_by_log)](const Progress& p) {
    if (p.stage != told_by_log) state->Report(p);
    return ProgressAction::kContinue;
  });
  return reporter;
}

void AddInputFile(CLI::App* command, const std::string& name, std::string& path,
                  const std::string& description) {
  // No existence check here: a missing file is bad input (exit 3), which its reader reports
  // naming the file, not a usage error.
  command->add_option(name, path, description)->required();
}

std::filesystem::path ExecutableDirectory(std::error_code& error) {
  return std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
}

}  // namespace rtcal::app
