#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ostream.h>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "rtcal/core/error.h"
#include "rtcal/core/parallel.h"
#include "rtcal/io/bal_file.h"
#include "rtcal/io/bal_network.h"
#include "rtcal/io/text_table.h"

#include "command_line.h"

namespace rtcal::app {
namespace {

namespace fs = std::filesystem;

struct BalArguments {
  std::string file;
  std::string output;         // empty: BalOutput's default
  io::BalSolveOptions solve;  // the command line's threads, iterations, tolerances, keep-at-limit
  bool quiet = false;
};

// Where the adjusted problem goes: `output` when given, else `<stem>-adjusted.txt` in the working
// directory, the stem being the input's name without ".bz2" and one more extension
// ("data/problem-49-7776-pre.txt.bz2" → "problem-49-7776-pre-adjusted.txt"). Not beside the
// input: published problems often sit in a shared, read-only directory. (No input's name gives
// itself: the default is longer than the stem by more than an extension; CheckBalOutput would
// refuse it anyway.)
fs::path BalOutput(const std::string& output, const std::string& input) {
  if (!output.empty()) return output;
  fs::path name = fs::path(input).filename();
  if (name.extension() == ".bz2") name = name.stem();
  return name.stem().string() + "-adjusted.txt";
}

// Refuses, before the solve, an output the run must not or cannot write: the input itself (a
// failed or cut run would otherwise have replaced the problem by its solution, or worse) or a
// directory.
void CheckBalOutput(const fs::path& output, const fs::path& input) {
  // The same file by another name or link; or, where the input is missing (the reader says so
  // next), the same path.
  std::error_code error;
  const bool same_file = fs::equivalent(output, input, error);
  if (same_file ||
      fs::absolute(output).lexically_normal() == fs::absolute(input).lexically_normal()) {
    throw InputError("the output file is the input file; name another with --output",
                     {output.string(), 0, 0, ""});
  }
  if (fs::is_directory(output, error)) {
    throw InputError("the output file is a directory; name a file with --output",
                     {output.string(), 0, 0, ""});
  }
}

// A cost with the RMS residual per image coordinate it means over `observations`.
std::string ShowCost(double cost, int observations) {
  return fmt::format("{} px² (RMS {:.3f} px per coordinate)", io::FormatNumber(cost),
                     std::sqrt(cost / std::max(1, observations)));
}

// Fresh memory costs a BAL solve more than one would think: on a virtual machine
// the first touch of a 4 KiB page took about 9 µs, so the 60 MB of a mid-sized BAL problem were
// 0.1 s of a 0.45 s run. So the heap is asked to come in 2 MiB transparent huge pages (Debian's
// policy is `madvise`: a process must ask), as glibc does with `glibc.malloc.hugetlb=1` — a tunable
// read from the environment at start-up, which a process cannot set for itself: the heap is
// reserved in one large step and advised once, large blocks come from it rather than from mmaps
// of their own, threads share it, and it is not trimmed between steps. Untouched, the reserve
// costs nothing (address space only). Without glibc, or where the advice fails, nothing changes.
// Called before the problem is read, so that its memory comes from the advised heap. Project
// runs do not ask: fresh pages are a few per cent of their time, while huge pages raise their
// peak memory by a seventh (a 100-image ring: 5.6 s and 314 MB with them, 6.0 s and 275 MB
// without).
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

int RunBal(const BalArguments& args) {
  AskForHugePages();
  const auto start = std::chrono::steady_clock::now();
  const fs::path output = BalOutput(args.output, args.file);
  CheckBalOutput(output, args.file);
  const io::BalProblem problem = io::ReadBalProblem(args.file);
  if (!args.quiet) {
    fmt::print(std::cerr, "rtcal_ba bal: {} ({} cameras, {} points, {} observations)\n", args.file,
               problem.cameras.size(), problem.points.size(), problem.observations.size());
  }
  const io::BalSolution solution =
      io::SolveBalProblem(problem, args.solve, StderrReporter(args.quiet));
  // The output's directory is made when missing, as every command's output directory's parent.
  std::error_code error;
  if (output.has_parent_path() && !fs::create_directories(output.parent_path(), error) && error) {
    throw OutputError(fmt::format("cannot write output (create directory: {})", error.message()),
                      output.parent_path().string());
  }
  io::WriteBalProblem(solution.adjusted, output);
  const double whole_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const int observations = static_cast<int>(problem.observations.size());
  const bool dropped = solution.kept_observations < observations;
  fmt::print("{}\n", args.file);
  fmt::print("  cameras                 {}\n", problem.cameras.size());
  fmt::print("  points                  {}\n", problem.points.size());
  fmt::print("  observations            {}, {} adjusted\n", observations,
             solution.kept_observations);
  fmt::print(
      "  left out                {} observations behind their camera; {} points seen in front of "
      "fewer than 2 cameras, with {} observations\n",
      solution.dropped_behind_camera, solution.dropped_points,
      solution.dropped_observations_of_dropped_points);
  // BAL's cost over every observation, as the published initial costs and BalCost of the written
  // file give it; over the adjusted ones too when some were left out (their residuals, behind
  // the camera, can dominate the sum).
  auto costs = [&](const char* label, double all, double kept) {
    fmt::print("  {:<24}{}\n", label, ShowCost(all, observations));
    if (dropped) {
      fmt::print("  {:<24}{} over the adjusted observations\n", "",
                 ShowCost(kept, solution.kept_observations));
    }
  };
  costs("initial cost", solution.initial_cost, solution.initial_cost_kept);
  costs("final cost", solution.final_cost, solution.final_cost_kept);
  fmt::print("  iterations              {}\n", solution.iterations);
  fmt::print("  termination             {}{}\n", solution.solver.termination,
             solution.solver.at_iteration_limit ? " (not converged; kept: --keep-at-limit)" : "");
  fmt::print("  solve time              {:.3f} s ({} threads)\n", solution.solver.solve_seconds,
             ResolveThreads(args.solve.num_threads));
  fmt::print("  whole time              {:.3f} s\n", whole_seconds);
  fmt::print("  wrote                   {}\n", output.string());
  return kExitSuccess;
}

}  // namespace

void AddBalCommand(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<BalArguments>();
  CLI::App* command = app.add_subcommand(
      "bal",
      "Solve a Bundle Adjustment in the Large problem (BAL text, plain or .bz2) and write the "
      "adjusted problem");
  AddInputFile(command, "file", args->file,
               "BAL problem (format: rtcal/io/bal_file.h; bzip2 recognised by its content)");
  command->add_option("-o,--output", args->output,
                      "adjusted problem, BAL text; bzip2 when the name ends in .bz2 (default: "
                      "<input stem>-adjusted.txt in the working directory)");
  command
      ->add_option("-j,--threads", args->solve.num_threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  command
      ->add_option("--max-iterations", args->solve.max_iterations,
                   fmt::format("Levenberg–Marquardt iterations at most (default {}); a solve that "
                               "stops there gives no result (exit 4) unless --keep-at-limit",
                               args->solve.max_iterations))
      ->check(CLI::Range(1, 100000));
  // Ceres' convergence tests, as Ceres words them (its bundle_adjuster example runs at function
  // and gradient tolerance 1e-16, parameter tolerance 1e-8, 50 iterations).
  const auto tolerance = [&](const char* name, double* value, const char* what) {
    command->add_option(name, *value, fmt::format("{} (default {:g})", what, *value))
        ->check(CLI::Range(0.0, 1.0));
  };
  tolerance("--function-tolerance", &args->solve.function_tolerance,
            "converged when |cost change| / cost falls to this");
  tolerance("--gradient-tolerance", &args->solve.gradient_tolerance,
            "converged when the gradient's max norm falls to this");
  tolerance("--parameter-tolerance", &args->solve.parameter_tolerance,
            "converged when |step| / (|x| + tolerance) falls to this");
  command->add_flag("--keep-at-limit", args->solve.estimates_at_iteration_limit,
                    "at --max-iterations short of convergence, write the last point reached (as "
                    "Ceres does) instead of failing");
  command->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  command->callback([args, &run] { run = [args] { return RunBal(*args); }; });
}

}  // namespace rtcal::app
