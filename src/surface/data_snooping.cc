#include "data_snooping.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/huge_pages.h"
#include "rtcal/core/parallel.h"
#include "rtcal/core/statistics.h"

namespace rtcal::surface::internal {
namespace {

// σ of the active residuals, robust to outliers (rtcal::RobustSigma).
double ActiveRobustSigma(const std::vector<double>& residuals, const std::vector<bool>& active) {
  std::vector<double> kept;
  for (size_t i = 0; i < residuals.size(); ++i)
    if (active[i]) kept.push_back(residuals[i]);
  return RobustSigma(std::move(kept));
}

// Pope's externally studentised residuals t_i = e_i / (s_(i) √r_i) for the active observations,
// with s_(i)² = (Σe² − e_i²/r_i)/(redundancy − 1) the variance factor without observation i
// (Student t with redundancy − 1 dof); for set-aside ones the prediction statistic
// e_i / (s √(1 + jᵀ N⁻¹ j)).
void TestValues(const LeastSquaresState& s, const std::vector<bool>& active, int redundancy,
                int threads, std::vector<double>* values, std::vector<double>* redundancy_numbers) {
  const size_t n = s.residuals.size();
  AssignLarge(*values, n, 0.0);
  AssignLarge(*redundancy_numbers, n, 0.0);
  const double variance = redundancy > 0 ? s.weighted_square_sum / redundancy : 0.0;
  ParallelFor(threads, n, [&](int, std::size_t begin, std::size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const double leverage = s.leverages[i];
      const double e = s.residuals[i];
      if (!active[i]) {
        if (variance > 0) (*values)[i] = e / std::sqrt(variance * (1 + leverage));
        continue;
      }
      const double r = 1 - leverage;
      (*redundancy_numbers)[i] = r;
      // An observation with (almost) no redundancy controls itself: its residual says nothing.
      if (redundancy < 2 || r < 1e-6) continue;
      const double without = (s.weighted_square_sum - e * e / r) / (redundancy - 1);
      if (without > 0) (*values)[i] = e / std::sqrt(without * r);
    }
  });
}

// Observations per unknown above which a round's decisions are taken together (redundancy numbers
// are then ≥ 1 − 1/kBatchRatio).
constexpr int kBatchRatio = 20;
// A bound on snooping rounds; each one re-solves the whole problem.
constexpr int kMaxRounds = 200;

}  // namespace

void CheckSnoopingAlpha(double alpha) {
  if (!(alpha >= 0 && alpha < 1)) {
    throw InvalidArgumentError("snooping alpha", "in [0, 1)", fmt::format("{}", alpha));
  }
}

void CheckPositionsFinite(const MeasuredPoints& points) {
  for (const auto& p : points) {
    if (!p.position_m.allFinite()) {
      throw InvalidArgumentError(fmt::format("point '{}' position", p.id), "finite",
                                 "a non-finite coordinate");
    }
  }
}

SnoopingOutcome RunDataSnooping(SnoopableProblem& problem, double alpha, SnoopingLevel level,
                                int max_blunders, const Reporter& reporter,
                                const std::string& stage) {
  const int n = problem.Size();
  const int unknowns = problem.Unknowns();
  const bool snooping = alpha > 0;
  if (max_blunders < 0 || max_blunders > n / 2) max_blunders = max_blunders < 0 ? n / 4 : n / 2;
  if (!snooping) max_blunders = 0;
  SnoopingOutcome out;
  out.active.assign(n, true);
  out.test_alpha = !snooping ? 0.0 : level == SnoopingLevel::kFamily ? SidakLevel(alpha, n) : alpha;

  problem.UpdateWeights();
  if (snooping) {
    // A robust start, so that a group of blunders cannot drag the least-squares fit towards
    // itself and hide (mask) one another: Cauchy loss at the robust scale of the residuals,
    // rescaled as the fit settles; observations beyond the critical value are set aside first.
    // Starting from the caller's estimate, not from a plain least-squares solve, which the
    // blunders would already have dragged away.
    std::vector<double> residuals;
    Residuals(problem, &residuals);
    for (int pass = 0; pass < 3; ++pass) {
      const double sigma = ActiveRobustSigma(residuals, out.active);
      if (!(sigma > 0)) break;
      // Cauchy's 95 % efficiency; converged only as far as a start needs.
      out.iterations += Solve(problem, out.active, 2.385 * sigma, kStartStepTolerance).iterations;
      Residuals(problem, &residuals);
    }
    const double z = NormalCriticalValue(out.test_alpha);
    const double sigma = ActiveRobustSigma(residuals, out.active);
    std::vector<std::pair<double, int>> suspects;
    for (int i = 0; i < n; ++i) {
      if (std::abs(residuals[i]) > z * sigma) {
        suspects.push_back({-std::abs(residuals[i]), i});
      }
    }
    std::sort(suspects.begin(), suspects.end());
    for (const auto& suspect : suspects) {
      if (static_cast<int>(out.set_aside.size()) >= max_blunders) break;
      out.active[suspect.second] = false;
      out.set_aside.push_back(suspect.second);
    }
  }

  for (int round = 1;; ++round) {
    problem.UpdateWeights();
    SolveOutcome solved = Solve(problem, out.active, 0.0);
    out.iterations += solved.iterations;
    Evaluate(problem, solved.at_estimate, &out.state);
    out.redundancy_total = out.state.used - unknowns;
    out.critical_value = snooping && out.redundancy_total > 1
                             ? StudentTQuantile(1 - out.test_alpha / 2, out.redundancy_total - 1)
                             : 0.0;
    TestValues(out.state, out.active, out.redundancy_total, problem.Threads(), &out.test_values,
               &out.redundancy);
    const ProgressAction action =
        reporter.Report({stage, round, 0,
                         fmt::format("{}, {} set aside", problem.DescribeSigma0(out.Sigma0()),
                                     out.set_aside.size())});
    if (action == ProgressAction::kCancel) {
      out.cancelled = true;
      break;
    }
    if (!snooping || round >= kMaxRounds) break;

    // With many more observations than unknowns (redundancy numbers all near 1) the residuals
    // are nearly uncorrelated, so every decision of a round can be taken at once; otherwise one
    // at a time, as Baarda's iteration prescribes: re-admit the set-aside observation that fits
    // best if it passes, else set aside the worst active one if it fails, else stop.
    const bool batch = n >= kBatchRatio * unknowns;
    std::vector<int> readmit, reject;
    int best_readmit = -1, worst = -1;
    for (int i = 0; i < n; ++i) {
      const double t = std::abs(out.test_values[i]);
      if (!out.active[i] && t <= out.critical_value) {
        readmit.push_back(i);
        if (best_readmit < 0 || t < std::abs(out.test_values[best_readmit])) best_readmit = i;
      }
      if (out.active[i] && t > out.critical_value) reject.push_back(i);
      if (out.active[i] && (worst < 0 || t > std::abs(out.test_values[worst]))) worst = i;
    }
    if (!readmit.empty()) {
      if (!batch) readmit = {best_readmit};
      for (int i : readmit) {
        out.active[i] = true;
        out.set_aside.erase(std::find(out.set_aside.begin(), out.set_aside.end(), i));
      }
      continue;
    }
    if (reject.empty() || worst < 0) break;
    if (!batch) {
      reject = {worst};
    } else {
      std::sort(reject.begin(), reject.end(), [&](int a, int b) {
        return std::abs(out.test_values[a]) > std::abs(out.test_values[b]);
      });
    }
    int removed = 0;
    for (int i : reject) {
      // Keep at least two degrees of freedom so that the tests stay defined.
      if (static_cast<int>(out.set_aside.size()) >= max_blunders ||
          out.state.used - removed <= unknowns + 2) {
        break;
      }
      out.active[i] = false;
      out.set_aside.push_back(i);
      ++removed;
      reporter.Log(LogLevel::kInfo,
                   fmt::format("{}: {} set aside (test value {:.2f} > {:.2f})", stage,
                               problem.Name(i), out.test_values[i], out.critical_value));
    }
    if (removed == 0) break;
  }
  return out;
}

}  // namespace rtcal::surface::internal
