// rtcal_ba: the batch front end of the rtcal library. The only code of rtcal that parses flags,
// prints and exits; all work is done by the library.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string_view>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "rtcal/core/version.h"

#include "commands.h"
#include "run_guarded.h"

namespace {

constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0   success\n"
    "  2   usage error (bad command line)\n"
    "  3   bad input (missing, malformed or invalid project, calibration or data file),\n"
    "      or an output that cannot be written\n"
    "  4   solve failed (degenerate geometry, rank defect, divergence)\n"
    "  5   device error (capture hardware missing, access denied, failed)\n"
    "  70  internal error (a bug in rtcal; please report it)\n";

int Main(int argc, char** argv) {
  CLI::App app{fmt::format(
      "rtcal_ba {}: photogrammetric bundle adjustment and reflector surface calibration",
      rtcal::VersionString())};
  app.set_version_flag("--version", std::string("rtcal_ba ") + rtcal::VersionString());
  app.footer(kExitCodeHelp);
  app.require_subcommand(0, 1);
  std::function<int()> run;
  rtcal::app::AddProjectCommand(app, run);
  rtcal::app::AddSurfaceCommand(app, run);
  rtcal::app::AddSimCommand(app, run);
  rtcal::app::AddStudyCommand(app, run);
  rtcal::app::AddDeflectionCommands(app, run);
  rtcal::app::AddElevationCommand(app, run);
  rtcal::app::AddRangeCommands(app, run);
  rtcal::app::AddBalCommand(app, run);
  rtcal::app::AddCameraCommands(app, run);
  rtcal::app::AddImportCommands(app, run);
  rtcal::app::AddCalibrateCommand(app, run);

  if (const auto exit_code = rtcal::app::ParseCommandLine(
          app, [&] { app.parse(argc, argv); }, std::cout, std::cerr)) {
    return *exit_code;
  }

  if (run) return run();
  std::cout << app.help();
  return rtcal::app::kExitSuccess;
}

}  // namespace

namespace {

// Fresh memory costs a short job more than its arithmetic: on a virtual machine
// the first touch of a 4 KiB page took about 9 µs, so the 60 MB of a mid-sized BAL problem were
// 0.1 s of a 0.45 s run. So the heap is asked to come in 2 MiB transparent huge pages (Debian's
// policy is `madvise`: a process must ask), as glibc does with `glibc.malloc.hugetlb=1` — a tunable
// read from the environment at start-up, which a process cannot set for itself: the heap is
// reserved in one large step and advised once, large blocks come from it rather than from mmaps
// of their own, threads share it, and it is not trimmed between steps. Untouched, the reserve
// costs nothing (address space only). Without glibc, or where the advice fails, nothing changes.
void AskForHugePages() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kReserve = std::size_t{1} << 30;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  if (mallopt(M_TOP_PAD, static_cast<int>(kReserve)) != 1) return;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kReserve));
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_ARENA_MAX, 1);
  void* probe = std::malloc(1 << 20);  // a step of the heap, with the reserve
  const auto begin = reinterpret_cast<std::uintptr_t>(probe);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t aligned = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (end > aligned) madvise(reinterpret_cast<void*>(aligned), end - aligned, MADV_HUGEPAGE);
  std::free(probe);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  // Only for `bal`: a project run is long enough that fresh pages are a few per cent of its time,
  // while huge pages raise its peak memory by a seventh (a 100-image ring: 5.6 s and 314 MB with
  // them, 6.0 s and 275 MB without).
  if (argc > 1 && std::string_view(argv[1]) == "bal") AskForHugePages();
  return rtcal::app::RunGuarded(
      "rtcal_ba", [&] { return Main(argc, argv); }, std::cerr);
}
