// Bundle adjustment on the standard BAL problems and a simulated photogrammetric network:
// rtcal's engine against plain Ceres (not a test: no assertions, run by hand).
//
//   build/release/tests/bench/rtcal_adjust_bench [--threads N] [--repeats N] [--max-iterations N]
//       [--function-tolerance T] [--sparse] [--problem FILE]... [--write-kept DIR]
//       [--covariance-bal] [--project FILE]... [--solvers rtcal,iterative,sparse]
//
// --project: the whole job `rtcal_ba PROJECT` does, in process and without writing its files
// (interior orientation, start values, the adjustment with the project's options — covariance of
// the points included — and the surface analysis), against Ceres ITERATIVE_SCHUR (Schur–Jacobi)
// and SPARSE_SCHUR solving the same image observations from the same start values at the
// project's tolerances and the --threads given (the control and distances as rtcal takes them,
// network_covariance_baseline.h: the same problem to the same cost). Networks to try:
// `rtcal_ba sim tests/bench/networks/ring500.yaml --output R` and then --project R/project.yaml
// (also dish50x40000.yaml and dish100x38000.yaml there). Each runs in its own process, which
// reports its peak resident memory; --solvers picks which run (SPARSE_SCHUR takes ten minutes on
// ring500).
//
// Both solvers get the same problem: the observations of ToNetwork(problem) (those in front of
// their camera; rtcal solves it through io::SolveBalProblem, as `rtcal_ba bal` does),
// Levenberg–Marquardt, the same linear solver class with the points eliminated (DENSE_SCHUR, the
// dense reduced system rtcal's own minimiser factorises; --sparse: SPARSE_SCHUR for both, rtcal
// then on ceres::Solve), the same tolerances and threads, those of Ceres' bundle_adjuster example
// (examples/bundle_adjuster.cc in Ceres' source):
//   function_tolerance 1e-16, gradient_tolerance 1e-16, parameter_tolerance 1e-8, at most 50
//   iterations, the last point kept where the limit stops a solve (rtcal's
//   estimates_at_iteration_limit; `rtcal_ba bal --keep-at-limit` runs it so as a whole process).
// --write-kept DIR writes each problem's kept observations as DIR/<stem>-kept.txt, so that other
// solvers (the example's own binary) can be run, outside the project, on exactly that problem.
// The baseline ("plain Ceres") is the classic BAL functor: 9-parameter angle-axis camera, 3-parameter
// point, automatic differentiation, no normalisation or perturbation of the problem. Wall times
// include building the problem (and for rtcal checking the network, the rank and the datum).
//
// The simulated 50-image / 2000-target network (simulated_covariance_network.cc) runs after the
// BAL problems when none is named: time to convergence against plain Ceres on the same network
// (network_covariance_baseline.h: autodiff collinearity, the same fixed control points), and the
// covariance of all points against ceres::Covariance on the same fixed datum; --covariance-bal
// runs the covariance comparison on the shrunk Ladybug problem as well.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rtcal/adjust/bundle_adjustment.h"
#include "rtcal/core/error.h"
#include "rtcal/core/progress.h"
#include "rtcal/io/bal_file.h"
#include "rtcal/io/bal_network.h"
#include "rtcal/io/project.h"
#include "rtcal/pipeline/run_project.h"

#include "network_covariance_baseline.h"

namespace rtcal::bench {
// The simulated 50-image / 2000-target convergent network (simulated_covariance_network.cc).
adjust::Network SimulatedCovarianceNetwork();

namespace {

namespace fs = std::filesystem;

// The classic BAL reprojection error (Snavely's camera model, as in the file comment of
// rtcal/io/bal_file.h): camera = angle-axis, translation, f, k1, k2.
struct BalReprojectionError {
  explicit BalReprojectionError(const Eigen::Vector2d& observed) : observed_(observed) {}

  template <typename T>
  bool operator()(const T* camera, const T* point, T* residuals) const {
    T p[3];
    ceres::AngleAxisRotatePoint(camera, point, p);
    p[0] += camera[3];
    p[1] += camera[4];
    p[2] += camera[5];
    const T xp = -p[0] / p[2];
    const T yp = -p[1] / p[2];
    const T r2 = xp * xp + yp * yp;
    const T distortion = T(1) + r2 * (camera[7] + r2 * camera[8]);
    residuals[0] = camera[6] * distortion * xp - observed_.x();
    residuals[1] = camera[6] * distortion * yp - observed_.y();
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& observed) {
    return new ceres::AutoDiffCostFunction<BalReprojectionError, 2, 9, 3>(
        new BalReprojectionError(observed));
  }

 private:
  Eigen::Vector2d observed_;
};

struct Settings {
  int num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int max_iterations = 50;
  double function_tolerance = 1e-16;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-16;
  int repeats = 3;  // each solver runs this often, alternating; the run of median wall time counts
  bool sparse = false;  // SPARSE_SCHUR instead of DENSE_SCHUR for both
};

// The run of median wall time among `runs` (this machine's timings scatter by tens of per cent).
template <typename Run>
Run Median(std::vector<Run> runs) {
  std::sort(runs.begin(), runs.end(),
            [](const Run& a, const Run& b) { return a.wall_seconds < b.wall_seconds; });
  return runs[runs.size() / 2];
}

struct Run {
  bool ok = false;
  std::string note;
  double wall_seconds = 0.0;   // building the problem and solving
  double solve_seconds = 0.0;  // the solver alone
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;      // the solver's own
  double final_bal_cost = 0.0;  // BalCost of the solution over the same observations
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ceres::Solve with the benchmark's settings, `eliminated` in the first elimination group; the
// run's times and costs from its summary.
// `type`: Settings' DENSE_SCHUR or SPARSE_SCHUR unless given (ITERATIVE_SCHUR with Schur–Jacobi
// for the projects).
Run SolveWithCeres(ceres::Problem* problem, const std::vector<double*>& eliminated,
                   const std::vector<double*>& reduced, const Settings& settings,
                   std::optional<ceres::LinearSolverType> type = std::nullopt) {
  ceres::Solver::Options options;
  options.linear_solver_type = type              ? *type
                               : settings.sparse ? ceres::SPARSE_SCHUR
                                                 : ceres::DENSE_SCHUR;
  options.preconditioner_type = ceres::SCHUR_JACOBI;
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (double* block : eliminated) ordering->AddElementToGroup(block, 0);
  for (double* block : reduced) ordering->AddElementToGroup(block, 1);
  options.linear_solver_ordering.reset(ordering);
  options.num_threads = settings.num_threads;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = settings.function_tolerance;
  options.parameter_tolerance = settings.parameter_tolerance;
  options.gradient_tolerance = settings.gradient_tolerance;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  Run run;
  run.solve_seconds = summary.total_time_in_seconds;
  run.ok = summary.IsSolutionUsable();
  run.note = ceres::TerminationTypeToString(summary.termination_type);
  if (!run.ok) run.note += ": " + summary.message;
  run.iterations = static_cast<int>(summary.iterations.size()) - 1;  // iteration 0 is the start
  run.initial_cost = summary.initial_cost;
  run.final_cost = summary.final_cost;
  return run;
}

Run SolvePlainCeres(io::BalProblem problem, const Settings& settings) {
  const auto start = std::chrono::steady_clock::now();
  ceres::Problem ceres_problem;
  for (const io::BalObservation& observation : problem.observations) {
    ceres_problem.AddResidualBlock(BalReprojectionError::Create(observation.xy_px), nullptr,
                                   problem.cameras[observation.camera_index].data(),
                                   problem.points[observation.point_index].data());
  }
  std::vector<double*> points;
  std::vector<double*> cameras;
  for (Eigen::Vector3d& point : problem.points) {
    if (ceres_problem.HasParameterBlock(point.data())) points.push_back(point.data());
  }
  for (io::BalCamera& camera : problem.cameras) {
    if (ceres_problem.HasParameterBlock(camera.data())) cameras.push_back(camera.data());
  }
  Run run = SolveWithCeres(&ceres_problem, points, cameras, settings);
  run.wall_seconds = SecondsSince(start);
  run.final_bal_cost = io::BalCost(problem);
  return run;
}

// Plain Ceres on the simulated network (CeresNetworkProblem: the same image points and fixed
// control points as rtcal's adjustment, autodiff collinearity).
Run SolvePlainCeresNetwork(const adjust::Network& network, const Settings& settings) {
  const auto start = std::chrono::steady_clock::now();
  CeresNetworkProblem ceres_network(network);
  Run run = SolveWithCeres(&ceres_network.problem(), ceres_network.EliminatedPoints(),
                           ceres_network.ReducedBlocks(), settings);
  run.wall_seconds = SecondsSince(start);
  return run;
}

// The benchmark's settings as a BAL solve's options.
io::BalSolveOptions BalOptions(const Settings& settings) {
  io::BalSolveOptions options;
  options.linear_solver =
      settings.sparse ? adjust::LinearSolver::kSparseSchur : adjust::LinearSolver::kDenseSchur;
  options.num_threads = settings.num_threads;
  options.max_iterations = settings.max_iterations;
  options.function_tolerance = settings.function_tolerance;
  options.parameter_tolerance = settings.parameter_tolerance;
  options.gradient_tolerance = settings.gradient_tolerance;
  options.estimates_at_iteration_limit = true;  // as Ceres gives them
  return options;
}

// The adjustment options of a BAL solve (a free network, no covariance) at the settings.
adjust::AdjustmentOptions RtcalOptions(const Settings& settings) {
  return io::BalAdjustmentOptions(BalOptions(settings));
}

// A run of rtcal's adjustment from its summary; `wall_seconds`: AdjustBundle's whole call.
Run RtcalRun(const adjust::SolverSummary& solver, double wall_seconds) {
  Run run;
  run.wall_seconds = wall_seconds;
  run.solve_seconds = solver.solve_seconds;
  run.ok = true;
  run.note = solver.termination;
  run.iterations = static_cast<int>(solver.iterations.size()) - 1;
  run.initial_cost = solver.initial_cost;
  run.final_cost = solver.final_cost;
  return run;
}

// The run `solve` returns, or a failed one noting the rtcal::Error it threw.
template <typename Solve>
Run Attempt(const Solve& solve) {
  try {
    return solve();
  } catch (const Error& e) {
    Run run;
    run.note = e.what();
    return run;
  }
}

// AdjustBundle's run; `result` receives the adjustment.
Run SolveRtcal(const adjust::Network& network, const adjust::AdjustmentOptions& options,
               adjust::AdjustmentResult* result) {
  return Attempt([&] {
    const auto start = std::chrono::steady_clock::now();
    *result = adjust::AdjustBundle(network, options);
    return RtcalRun(result->solver, SecondsSince(start));
  });
}

// io::SolveBalProblem's run; its BAL cost over the observations plain Ceres is given.
Run SolveRtcalBal(const io::BalProblem& problem, const Settings& settings) {
  return Attempt([&] {
    const io::BalSolution solution = io::SolveBalProblem(problem, BalOptions(settings));
    Run run = RtcalRun(solution.solver, solution.adjustment_seconds);
    run.final_bal_cost = solution.final_cost_kept;
    return run;
  });
}

// The simulated network's adjustment as the speed comparison runs it: datum by its fixed control.
adjust::AdjustmentOptions RtcalNetworkOptions(const Settings& settings) {
  adjust::AdjustmentOptions options = RtcalOptions(settings);
  options.datum.kind = adjust::DatumKind::kControl;
  return options;
}

void PrintRun(const char* solver, const Run& run) {
  if (!run.ok && run.iterations == 0) {
    std::printf("  %-11s failed: %s\n", solver, run.note.c_str());
    return;
  }
  std::printf(
      "  %-11s wall %8.3f s  solve %8.3f s  iterations %3d  %7.1f ms/iteration  "
      "cost %.6e -> %.6e",
      solver, run.wall_seconds, run.solve_seconds, run.iterations,
      run.iterations > 0 ? 1e3 * run.solve_seconds / run.iterations : 0.0, run.initial_cost,
      run.final_cost);
  if (run.final_bal_cost > 0.0) std::printf(" (BAL cost %.6e)", run.final_bal_cost);
  std::printf("  %s\n", run.note.c_str());
}

// Prints the median runs of both solvers and their ratios.
void Compare(const std::vector<Run>& ceres_runs, const std::vector<Run>& rtcal_runs) {
  const Run ceres_run = Median(ceres_runs);
  PrintRun("plain Ceres", ceres_run);
  std::fflush(stdout);
  const Run rtcal_run = Median(rtcal_runs);
  PrintRun("rtcal", rtcal_run);
  if (rtcal_run.ok && ceres_run.ok) {
    std::printf(
        "  rtcal / plain Ceres: wall %.2f, solve %.2f, time per iteration %.2f; final cost "
        "ratio %.6f",
        rtcal_run.wall_seconds / ceres_run.wall_seconds,
        rtcal_run.solve_seconds / ceres_run.solve_seconds,
        (rtcal_run.solve_seconds / std::max(1, rtcal_run.iterations)) /
            (ceres_run.solve_seconds / std::max(1, ceres_run.iterations)),
        rtcal_run.final_cost / ceres_run.final_cost);
    if (ceres_run.final_bal_cost > 0.0) {
      std::printf("; final BAL cost %.6e vs %.6e (ratio %.6f)", rtcal_run.final_bal_cost,
                  ceres_run.final_bal_cost, rtcal_run.final_bal_cost / ceres_run.final_bal_cost);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

void BenchBalProblem(const fs::path& path, const Settings& settings, const fs::path& write_kept) {
  const io::BalProblem problem = io::ReadBalProblem(path);
  const io::BalNetwork converted = io::ToNetwork(problem);
  const io::BalProblem kept = io::KeptObservations(problem, converted);
  if (!write_kept.empty()) {
    fs::path name = path.filename();
    if (name.extension() == ".bz2") name = name.stem();
    const fs::path file = write_kept / (name.stem().string() + "-kept.txt");
    io::WriteBalProblem(kept, file);
    std::printf("wrote %s\n", file.c_str());
  }
  std::printf(
      "%s: %zu cameras, %zu points, %zu observations; left out: %d observations behind their "
      "camera, %d points seen in front of fewer than 2 cameras (with %d observations); initial "
      "BAL cost %.6e (of the kept observations: %.6e)\n",
      path.filename().c_str(), problem.cameras.size(), problem.points.size(),
      problem.observations.size(), converted.dropped_behind_camera, converted.dropped_points,
      converted.dropped_observations_of_dropped_points, io::BalCost(problem), io::BalCost(kept));
  std::fflush(stdout);
  std::vector<Run> ceres_runs;
  std::vector<Run> rtcal_runs;
  for (int r = 0; r < settings.repeats; ++r) {
    ceres_runs.push_back(SolvePlainCeres(kept, settings));
    rtcal_runs.push_back(SolveRtcalBal(problem, settings));
  }
  Compare(ceres_runs, rtcal_runs);
}

// Time to convergence on a photogrammetric network, alternating the solvers.
void BenchNetworkSpeed(const char* name, const adjust::Network& network, const Settings& settings) {
  std::printf("bundle adjustment, %s: %zu images, %zu points, %zu image points\n", name,
              network.images.size(), network.points.size(), network.image_points.size());
  std::fflush(stdout);
  std::vector<Run> ceres_runs;
  std::vector<Run> rtcal_runs;
  adjust::AdjustmentResult result;
  for (int r = 0; r < settings.repeats; ++r) {
    ceres_runs.push_back(SolvePlainCeresNetwork(network, settings));
    rtcal_runs.push_back(SolveRtcal(network, RtcalNetworkOptions(settings), &result));
  }
  Compare(ceres_runs, rtcal_runs);
}

// The covariance of every point of `network`: rtcal's reduced-system route against
// ceres::Covariance on the same fixed datum (the network's fixed control, or for a network without
// control rtcal's free network against Ceres with two images held), at rtcal's solution.
void BenchCovariance(const char* name, const adjust::Network& network, const Settings& settings) {
  std::printf("covariance, %s: %zu images, %zu points, %zu image points\n", name,
              network.images.size(), network.points.size(), network.image_points.size());
  std::fflush(stdout);
  adjust::AdjustmentOptions options =
      network.control.empty() ? RtcalOptions(settings) : RtcalNetworkOptions(settings);
  options.compute_covariance = true;
  adjust::AdjustmentResult result;
  try {
    result = adjust::AdjustBundle(network, options);
  } catch (const Error& e) {
    std::printf("  rtcal AdjustBundle failed: %s\n", e.what());
    return;
  }
  adjust::Network adjusted = network;
  for (std::size_t i = 0; i < adjusted.images.size(); ++i) {
    adjusted.images[i].cam_from_world = result.images[i].cam_from_world;
  }
  for (std::size_t p = 0; p < adjusted.points.size(); ++p) {
    adjusted.points[p].point_in_world = result.points[p].point_in_world;
  }
  for (std::size_t c = 0; c < adjusted.cameras.size(); ++c) {
    adjusted.cameras[c].model = result.cameras[c].model;
  }
  const CeresCovarianceTiming ceres_timing =
      TimeCeresPointCovariance(adjusted, settings.num_threads);
  double worst = 0.0;
  double rtcal_trace = 0.0;
  for (std::size_t p = 0; p < adjusted.points.size(); ++p) {
    const Eigen::Matrix3d& expected = ceres_timing.point_covariance[p];
    rtcal_trace += result.points[p].covariance.trace();
    if (expected.norm() > 0.0) {
      worst = std::max(worst, (result.points[p].covariance - expected).norm() / expected.norm());
    }
  }
  std::printf(
      "  ceres::Covariance (SPARSE_QR): %s, %.3f s for %d point blocks (sum of traces %.6e m2)\n",
      ceres_timing.ok ? "ok" : "FAILED", ceres_timing.seconds, ceres_timing.points,
      ceres_timing.trace_sum_m2);
  std::printf(
      "  rtcal (%s): covariance of everything %.3f s (solve %.3f s), sum of point traces %.6e "
      "m2; largest relative difference of a point covariance from Ceres' %.2e; Ceres / rtcal "
      "time %.1f\n",
      result.datum.c_str(), result.solver.covariance_seconds, result.solver.solve_seconds,
      rtcal_trace, worst, ceres_timing.seconds / result.solver.covariance_seconds);
  std::fflush(stdout);
}

// What a child process measured: the seconds it reports (the whole job, or a solve), and its
// peak resident memory.
struct Measured {
  bool ok = false;
  double seconds = 0.0;
  double peak_mib = 0.0;
};

// Runs `work` (returning the seconds to compare; it prints its own lines) in a child process, so
// that each solver's peak resident memory is its own (getrusage of the child, ru_maxrss) and no
// solver runs on memory another has fragmented. The parent holds only the project when it forks.
template <typename Work>
Measured InChildProcess(const Work& work) {
  int channel[2];
  if (pipe(channel) != 0) return {};
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    close(channel[0]);
    double seconds = -1.0;
    try {
      seconds = work();
    } catch (const std::exception& e) {
      std::printf("  failed: %s\n", e.what());
    }
    std::fflush(stdout);
    const ssize_t written = write(channel[1], &seconds, sizeof seconds);
    _exit(written == sizeof seconds ? 0 : 1);
  }
  close(channel[1]);
  double seconds = -1.0;
  const bool read_back = read(channel[0], &seconds, sizeof seconds) == sizeof seconds;
  close(channel[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  Measured measured;
  measured.ok = read_back && seconds >= 0.0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  measured.seconds = seconds;
  measured.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  return measured;
}

// The network RunProject adjusts (start values from the initialisation): the stages up to the
// bundle adjustment, which is cancelled before it begins.
adjust::Network StartNetwork(const io::Project& project) {
  Reporter reporter;
  reporter.OnProgress([](const Progress& progress) {
    return progress.stage == "project" && progress.message == "bundle adjustment"
               ? ProgressAction::kCancel
               : ProgressAction::kContinue;
  });
  pipeline::ProjectRun run = pipeline::RunProject(project, reporter);
  return std::move(run.network);
}

// The whole job on a project against plain Ceres' solvers on the same network and start, each in
// its own process (`solvers`: "rtcal", "iterative", "sparse").
void BenchProject(const fs::path& path, const Settings& settings,
                  const std::vector<std::string>& solvers) {
  io::Project project = io::ReadProject(path);
  project.adjustment.num_threads = settings.num_threads;
  std::printf("project %s, %d threads\n", path.string().c_str(), settings.num_threads);
  const auto wanted = [&](const char* solver) {
    return std::find(solvers.begin(), solvers.end(), solver) != solvers.end();
  };
  std::optional<Measured> rtcal;
  if (wanted("rtcal")) {
    rtcal = InChildProcess([&] {
      const auto start = std::chrono::steady_clock::now();
      const pipeline::ProjectRun run = pipeline::RunProject(project);
      const double whole_job = SecondsSince(start);
      const adjust::AdjustmentResult& a = run.adjustment;
      std::printf("  %zu images, %zu points, %zu image points\n", run.network.images.size(),
                  run.network.points.size(), run.network.image_points.size());
      std::printf(
          "  rtcal whole job %.2f s (adjustment: solve %.2f s, %zu iterations, covariance %.2f "
          "s), final cost %.9e, %s\n",
          whole_job, a.solver.solve_seconds, a.solver.iterations.size() - 1,
          a.solver.covariance_seconds, a.solver.final_cost, a.solver.linear_solver.c_str());
      return whole_job;
    });
    std::printf("  rtcal peak memory %.0f MiB\n", rtcal->peak_mib);
  }
  Settings ceres_settings = settings;
  ceres_settings.max_iterations = project.adjustment.max_iterations;
  ceres_settings.function_tolerance = project.adjustment.function_tolerance;
  ceres_settings.parameter_tolerance = project.adjustment.parameter_tolerance;
  ceres_settings.gradient_tolerance = project.adjustment.gradient_tolerance;
  std::optional<Measured> best;
  for (const auto& [name, type] :
       {std::pair{"iterative", ceres::ITERATIVE_SCHUR}, std::pair{"sparse", ceres::SPARSE_SCHUR}}) {
    if (!wanted(name)) continue;
    const Measured ceres = InChildProcess([&, type = type] {
      CeresNetworkProblem ceres_network(StartNetwork(project));
      const Run run = SolveWithCeres(&ceres_network.problem(), ceres_network.EliminatedPoints(),
                                     ceres_network.ReducedBlocks(), ceres_settings, type);
      std::printf("  Ceres %s: solve %.2f s, %d iterations, final cost %.9e, %s\n",
                  ceres::LinearSolverTypeToString(type), run.solve_seconds, run.iterations,
                  run.final_cost, run.note.c_str());
      return run.ok ? run.solve_seconds : -1.0;
    });
    std::printf("  Ceres %s peak memory %.0f MiB (the start values' stages included)\n",
                ceres::LinearSolverTypeToString(type), ceres.peak_mib);
    if (ceres.ok && (!best || ceres.seconds < best->seconds)) best = ceres;
  }
  if (rtcal && rtcal->ok && best) {
    std::printf(
        "  rtcal whole job / Ceres' best solve: %.2f (target 1.2: the solve plus 20 %% for "
        "statistics); peak memory rtcal / that Ceres run: %.2f (target 1.5)\n",
        rtcal->seconds / best->seconds, rtcal->peak_mib / best->peak_mib);
  }
}

int ParsePositive(const char* flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 1 || value > 100000) {
    std::fprintf(stderr, "%s needs a positive integer, got '%s'\n", flag, text);
    std::exit(2);
  }
  return static_cast<int>(value);
}

double ParseTolerance(const char* flag, const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value > 0.0) || !(value < 1.0)) {
    std::fprintf(stderr, "%s needs a number in (0, 1), got '%s'\n", flag, text);
    std::exit(2);
  }
  return value;
}

}  // namespace
}  // namespace rtcal::bench

int main(int argc, char** argv) {
  using namespace rtcal::bench;
  namespace fs = std::filesystem;
  Settings settings;
  std::vector<fs::path> problems;
  std::vector<fs::path> projects;
  bool covariance_bal = false;
  fs::path write_kept;
  std::vector<std::string> solvers = {"rtcal", "iterative", "sparse"};
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--threads") && has_value) {
      settings.num_threads = ParsePositive(argv[i], argv[i + 1]);
      ++i;
    } else if (!std::strcmp(argv[i], "--max-iterations") && has_value) {
      settings.max_iterations = ParsePositive(argv[i], argv[i + 1]);
      ++i;
    } else if (!std::strcmp(argv[i], "--function-tolerance") && has_value) {
      settings.function_tolerance = ParseTolerance(argv[i], argv[i + 1]);
      ++i;
    } else if (!std::strcmp(argv[i], "--repeats") && has_value) {
      settings.repeats = ParsePositive(argv[i], argv[i + 1]);
      ++i;
    } else if (!std::strcmp(argv[i], "--problem") && has_value) {
      problems.emplace_back(argv[++i]);
    } else if (!std::strcmp(argv[i], "--write-kept") && has_value) {
      write_kept = argv[++i];
    } else if (!std::strcmp(argv[i], "--project") && has_value) {
      projects.emplace_back(argv[++i]);
    } else if (!std::strcmp(argv[i], "--solvers") && has_value) {
      solvers.clear();
      std::string list = argv[++i];
      for (std::size_t begin = 0; begin <= list.size();) {
        const std::size_t comma = std::min(list.find(',', begin), list.size());
        solvers.push_back(list.substr(begin, comma - begin));
        begin = comma + 1;
      }
    } else if (!std::strcmp(argv[i], "--sparse")) {
      settings.sparse = true;
    } else if (!std::strcmp(argv[i], "--covariance-bal")) {
      covariance_bal = true;
    } else {
      std::fprintf(
          stderr,
          "usage: %s [--threads N] [--repeats N] [--max-iterations N] [--function-tolerance T] "
          "[--problem FILE]... [--write-kept DIR] "
          "[--covariance-bal] [--project FILE]... [--solvers rtcal,iterative,sparse]\n",
          argv[0]);
      return 2;
    }
  }
  const fs::path bal_dir = fs::path(RTCAL_SHARED_DATA_DIR) / "bal";
  const bool default_run = problems.empty() && !covariance_bal && projects.empty();
  if (default_run) {
    for (const char* file :
         {"bal-ladybug-problem-49-7776-pre-shrink-1800.txt.bz2", "problem-49-7776-pre.txt.bz2",
          "problem-21-11315-pre.txt.bz2", "problem-39-18060-pre.txt.bz2"}) {
      problems.push_back(bal_dir / file);
    }
  }
  std::printf("threads %d, max iterations %d, function/parameter/gradient tolerance %g/%g/%g, %s\n",
              settings.num_threads, settings.max_iterations, settings.function_tolerance,
              settings.parameter_tolerance, settings.gradient_tolerance,
              settings.sparse ? "SPARSE_SCHUR" : "DENSE_SCHUR");
  try {
    for (const fs::path& path : problems) BenchBalProblem(path, settings, write_kept);
    for (const fs::path& path : projects) BenchProject(path, settings, solvers);
    if (covariance_bal) {
      const rtcal::io::BalProblem problem = rtcal::io::ReadBalProblem(
          bal_dir / "bal-ladybug-problem-49-7776-pre-shrink-1800.txt.bz2");
      BenchCovariance("shrunk Ladybug (BAL)", rtcal::io::ToNetwork(problem).network, settings);
    }
    if (default_run || covariance_bal) {
      const rtcal::adjust::Network network = SimulatedCovarianceNetwork();
      if (default_run) BenchNetworkSpeed("simulated convergent network", network, settings);
      BenchCovariance("simulated convergent network", network, settings);
    }
  } catch (const rtcal::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
