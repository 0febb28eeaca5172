#include "rtcal/surface/panels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "rtcal/core/enum_name.h"
#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/surface/analysis.h"
#include "rtcal/surface/surface_analysis.h"

#include "panel_index.h"

namespace rtcal::surface {
namespace {

constexpr double kTwoPi = 2 * kPi;
// An adjuster may sit this far outside its panel's outline (on a corner, rounded in a file).
constexpr double kAdjusterTolerance_m = 1e-3;
// Relative pivot below which a panel's design matrix counts as rank deficient: the columns are
// O(1) in metres, so collinear points leave pivots of rounding size, far below this.
constexpr double kRankThreshold = 1e-9;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double SignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return twice / 2;
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool PolygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p,
                     double tolerance_m) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if (DistanceToSegment(p, a, b) <= tolerance_m) return true;
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool SectorContains(const RingSector& s, const Eigen::Vector2d& p, double tolerance_m) {
  const double r = p.norm();
  if (r < s.inner_radius_m - tolerance_m || r > s.outer_radius_m + tolerance_m) return false;
  const double width = s.end_azimuth_rad - s.start_azimuth_rad;
  if (width >= kTwoPi || r <= tolerance_m) return true;
  double from_start = std::fmod(std::atan2(p.y(), p.x()) - s.start_azimuth_rad, kTwoPi);
  if (from_start < 0) from_start += kTwoPi;
  // Rounding puts a point on the start edge just below it, a whole turn away.
  const double angular_tolerance = tolerance_m / r + 1e-12;
  return from_start <= width + angular_tolerance || kTwoPi - from_start <= angular_tolerance;
}

bool AllFinite(const Panel& panel) {
  bool finite =
      std::isfinite(panel.sector.inner_radius_m) && std::isfinite(panel.sector.outer_radius_m) &&
      std::isfinite(panel.sector.start_azimuth_rad) && std::isfinite(panel.sector.end_azimuth_rad);
  for (const auto& v : panel.polygon_m) finite = finite && v.allFinite();
  for (const auto& a : panel.adjusters) finite = finite && a.position_m.allFinite();
  return finite;
}

std::string ShapeProblem(const Panel& panel) {
  if (panel.shape == Panel::Shape::kRingSector) {
    const RingSector& s = panel.sector;
    if (!(s.inner_radius_m >= 0 && s.outer_radius_m > s.inner_radius_m)) {
      return fmt::format("needs 0 <= inner radius < outer radius, got {} m and {} m",
                         s.inner_radius_m, s.outer_radius_m);
    }
    const double width = s.end_azimuth_rad - s.start_azimuth_rad;
    if (!(width > 0 && width <= kTwoPi * (1 + 1e-12))) {
      return fmt::format(
          "needs a start azimuth below the end, at most a turn apart, got {}° to {}°",
          s.start_azimuth_rad / kDegree, s.end_azimuth_rad / kDegree);
    }
    return {};
  }
  if (panel.polygon_m.size() < 3) {
    return fmt::format("needs a polygon of at least 3 vertices, got {}", panel.polygon_m.size());
  }
  if (!(std::abs(SignedArea(panel.polygon_m)) > 0)) return "has a polygon of zero area";
  return {};
}

// The index of the first adjuster whose id an earlier one has; the count when none has. The
// adjusters in order of id, stably: each later one of a run of equal ids repeats an earlier, and
// the smallest such index is the first repeat (n log n, without a string copied).
std::size_t FirstRepeatedId(const std::vector<PanelAdjuster>& adjusters) {
  std::vector<std::size_t> by_id(adjusters.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::stable_sort(by_id.begin(), by_id.end(),
                   [&](std::size_t a, std::size_t b) { return adjusters[a].id < adjusters[b].id; });
  std::size_t first = adjusters.size();
  for (std::size_t k = 1; k < by_id.size(); ++k) {
    if (adjusters[by_id[k]].id == adjusters[by_id[k - 1]].id) first = std::min(first, by_id[k]);
  }
  return first;
}

// Points a little inside a panel, which the overlap search looks for in other panels: an interior
// point, and the outline's vertices and edge midpoints drawn 2 % of the way towards it. A
// polygon's interior point is its centroid. A ring sector's is its middle radius and azimuth, and
// its points are drawn in (radius, azimuth), where the sector is a rectangle: the centroid of a
// sector wider than a half turn lies outside it, in the hole or in a panel it does not overlap.
std::vector<Eigen::Vector2d> ProbesOf(const Panel& panel) {
  constexpr double kInwards = 0.02;
  std::vector<Eigen::Vector2d> out;
  if (panel.shape == Panel::Shape::kPolygon) {
    const Eigen::Vector2d centre = panel.Centre();
    const std::vector<Eigen::Vector2d>& outline = panel.polygon_m;
    out.push_back(centre);
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Eigen::Vector2d mid = (outline[i] + outline[(i + 1) % outline.size()]) / 2;
      out.push_back(outline[i] + kInwards * (centre - outline[i]));
      out.push_back(mid + kInwards * (centre - mid));
    }
    return out;
  }
  const RingSector& s = panel.sector;
  const double width = s.end_azimuth_rad - s.start_azimuth_rad;
  const Eigen::Vector2d middle((s.inner_radius_m + s.outer_radius_m) / 2,
                               s.start_azimuth_rad + width / 2);
  const auto inwards = [&](double r, double a) {
    const Eigen::Vector2d polar =
        Eigen::Vector2d(r, a) + kInwards * (middle - Eigen::Vector2d(r, a));
    return Eigen::Vector2d(polar.x() * std::cos(polar.y()), polar.x() * std::sin(polar.y()));
  };
  out.push_back(inwards(middle.x(), middle.y()));
  // Arcs in steps of at most 0.05 rad, vertices and midpoints.
  const int steps = std::max(1, static_cast<int>(std::ceil(width / 0.1)));
  for (int k = 0; k <= 2 * steps; ++k) {
    const double a = s.start_azimuth_rad + width * k / (2 * steps);
    out.push_back(inwards(s.outer_radius_m, a));
    out.push_back(inwards(s.inner_radius_m, a));
  }
  // The radial edges' midpoints.
  out.push_back(inwards(middle.x(), s.start_azimuth_rad));
  out.push_back(inwards(middle.x(), s.end_azimuth_rad));
  return out;
}

// Whether two ring sectors may share a probe (`ProbesOf`): each sector's probes lie at least 1 %
// of its radial and azimuthal extent inside it, so two sectors whose (radius, azimuth) rectangles
// meet in less than that — neighbours sharing an edge, the common case — cannot, and their
// probes (trigonometry each) need not be tested. Shrunk by a little less than 1 %, and the other
// widened by the tolerance of `Panel::Contains`, so that rounding only ever keeps a pair.
bool SectorsMayShareAProbe(const RingSector& a, const RingSector& b) {
  constexpr double kInside = 0.0099;
  constexpr double kAngleSlack = 1e-9;
  const auto may = [](const RingSector& probed, const RingSector& holder) {
    const double dr = kInside * (probed.outer_radius_m - probed.inner_radius_m);
    const double radial_slack = kAngleSlack * (1 + holder.outer_radius_m);
    if (probed.inner_radius_m + dr > holder.outer_radius_m + radial_slack ||
        probed.outer_radius_m - dr < holder.inner_radius_m - radial_slack) {
      return false;
    }
    const double width = probed.end_azimuth_rad - probed.start_azimuth_rad;
    const double holder_width = holder.end_azimuth_rad - holder.start_azimuth_rad;
    if (holder_width >= kTwoPi) return true;
    // The holder's start a turn-reduced distance d ahead of the probed sector's: it spans
    // [d, d + holder_width] and a turn before; the probes span [da, width − da].
    double d = std::fmod(holder.start_azimuth_rad - probed.start_azimuth_rad, kTwoPi);
    if (d < 0) d += kTwoPi;
    const double da = kInside * width;
    const double low = da - kAngleSlack, high = width - da + kAngleSlack;
    return (d <= high && d + holder_width >= low) ||
           (d - kTwoPi <= high && d - kTwoPi + holder_width >= low);
  };
  return may(a, b) || may(b, a);
}

}  // namespace

bool Panel::Contains(const Eigen::Vector2d& xy_m, double tolerance_m) const {
  return shape == Shape::kRingSector ? SectorContains(sector, xy_m, tolerance_m)
                                     : PolygonContains(polygon_m, xy_m, tolerance_m);
}

double Panel::Area() const {
  if (shape == Shape::kPolygon) return std::abs(SignedArea(polygon_m));
  const RingSector& s = sector;
  return (s.end_azimuth_rad - s.start_azimuth_rad) / 2 *
         (s.outer_radius_m * s.outer_radius_m - s.inner_radius_m * s.inner_radius_m);
}

Eigen::Vector2d Panel::Centre() const {
  if (shape == Shape::kPolygon) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < polygon_m.size(); ++i) {
      const Eigen::Vector2d& a = polygon_m[i];
      const Eigen::Vector2d& b = polygon_m[(i + 1) % polygon_m.size()];
      sum += (a + b) * Cross(a, b);
    }
    return sum / (6 * SignedArea(polygon_m));
  }
  // The centroid of an annular sector of half-angle α: (2/3)(R³ − r³)/(R² − r²) · sin α / α.
  const RingSector& s = sector;
  const double half = (s.end_azimuth_rad - s.start_azimuth_rad) / 2;
  const double ri = s.inner_radius_m, ro = s.outer_radius_m;
  const double rho =
      2.0 / 3.0 * (ro * ro * ro - ri * ri * ri) / (ro * ro - ri * ri) * std::sin(half) / half;
  const double mid = s.start_azimuth_rad + half;
  return rho * Eigen::Vector2d(std::cos(mid), std::sin(mid));
}

std::vector<Eigen::Vector2d> Panel::Outline(double max_arc_step_rad) const {
  if (shape == Shape::kPolygon) return polygon_m;
  const RingSector& s = sector;
  const double width = s.end_azimuth_rad - s.start_azimuth_rad;
  const int steps = std::max(1, static_cast<int>(std::ceil(width / max_arc_step_rad)));
  const auto at = [&](double r, int k) {
    const double a = s.start_azimuth_rad + width * k / steps;
    return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  };
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k <= steps; ++k) out.push_back(at(s.outer_radius_m, k));
  if (s.inner_radius_m > 0) {
    for (int k = steps; k >= 0; --k) out.push_back(at(s.inner_radius_m, k));
  } else if (width < kTwoPi) {
    out.emplace_back(0, 0);
  }
  return out;
}

std::string Panel::Problem() const {
  const auto name = [&] { return fmt::format("panel '{}'", id); };
  if (id.empty()) return "a panel has an empty id";
  if (!AllFinite(*this)) return name() + " has a number that is not finite";
  if (const std::string shape_problem = ShapeProblem(*this); !shape_problem.empty()) {
    return name() + " " + shape_problem;
  }
  if (adjusters.size() < 3) {
    return fmt::format("{} has {} adjusters; a rigid panel needs at least 3", name(),
                       adjusters.size());
  }
  const std::size_t repeated = FirstRepeatedId(adjusters);
  const Eigen::Vector2d centre = Centre();
  // An adjuster's row of the design matrix [1, u, v] of piston and both tilts about the centre.
  const auto design_row = [&](const PanelAdjuster& a) {
    return Eigen::RowVector3d(1.0, a.position_m.x() - centre.x(), a.position_m.y() - centre.y());
  };
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < adjusters.size(); ++k) {
    const PanelAdjuster& a = adjusters[k];
    if (a.id.empty()) return fmt::format("{} has an adjuster with an empty id", name());
    if (k == repeated) return fmt::format("{} lists adjuster '{}' twice", name(), a.id);
    if (!Contains(a.position_m, kAdjusterTolerance_m)) {
      return fmt::format("{}: adjuster '{}' at ({:.4f}, {:.4f}) m lies outside the panel", name(),
                         a.id, a.position_m.x(), a.position_m.y());
    }
    normal += design_row(a).transpose() * design_row(a);
  }
  // The rank of the design rows [1, u, v] (can the adjusters set piston and both tilts): clear
  // from the normal matrix's eigenvalues unless they are far apart; then the rows' pivoted QR
  // at kRankThreshold decides. (Its last pivot is at least σ_min, its first at most σ_max, so a
  // σ_min / σ_max above 1e-6 is rank 3 with room for the squared matrix's rounding.)
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(normal, Eigen::EigenvaluesOnly).eigenvalues();
  if (eigenvalues(0) > 1e-12 * eigenvalues(2)) return {};
  Eigen::MatrixXd plane(adjusters.size(), 3);
  for (std::size_t k = 0; k < adjusters.size(); ++k) plane.row(k) = design_row(adjusters[k]);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(plane);
  qr.setThreshold(kRankThreshold);
  if (qr.rank() < 3) {
    return name() + " has its adjusters on one line: they cannot set both tilts";
  }
  return {};
}

int PanelLayout::PanelAt(const Eigen::Vector2d& xy_m) const {
  for (std::size_t k = 0; k < panels.size(); ++k) {
    if (panels[k].Contains(xy_m)) return static_cast<int>(k);
  }
  return -1;
}

std::optional<PanelLayout::Problem> PanelLayout::FirstProblem() const {
  if (panels.empty()) return Problem{-1, "a panel layout needs at least one panel, got none"};
  if (panels.size() > static_cast<std::size_t>(kMaxLayoutPanels)) {
    return Problem{-1, fmt::format("a panel layout holds at most {} panels, got {}",
                                   kMaxLayoutPanels, panels.size())};
  }
  // Only panels the index finds near each other are tested for overlap; a panel with a problem
  // of its shape is not indexed (it ends the search before any later panel is compared with it).
  std::vector<bool> usable(panels.size());
  for (std::size_t k = 0; k < panels.size(); ++k) {
    usable[k] = AllFinite(panels[k]) && ShapeProblem(panels[k]).empty();
  }
  const PanelIndex index(panels, usable);
  // Each panel's probes, made when a pair first needs them.
  std::vector<std::vector<Eigen::Vector2d>> probes(panels.size());
  const auto probes_of = [&](int k) -> const std::vector<Eigen::Vector2d>& {
    if (probes[k].empty()) probes[k] = ProbesOf(panels[k]);
    return probes[k];
  };
  const auto holds_one_of = [](const Panel& panel, const std::vector<Eigen::Vector2d>& points) {
    return std::any_of(points.begin(), points.end(),
                       [&](const Eigen::Vector2d& p) { return panel.Contains(p); });
  };
  std::map<std::string, int> ids;
  std::vector<int> near;
  for (int k = 0; k < static_cast<int>(panels.size()); ++k) {
    if (std::string problem = panels[k].Problem(); !problem.empty()) {
      return Problem{k, std::move(problem)};
    }
    if (!ids.emplace(panels[k].id, k).second) {
      return Problem{k, fmt::format("panel id '{}' is given twice", panels[k].id)};
    }
    index.Near(k, near);
    for (const int other : near) {
      if (other >= k) break;  // ascending: the earlier panels are done
      if (panels[k].shape == Panel::Shape::kRingSector &&
          panels[other].shape == Panel::Shape::kRingSector &&
          !SectorsMayShareAProbe(panels[k].sector, panels[other].sector)) {
        continue;
      }
      if (holds_one_of(panels[other], probes_of(k)) || holds_one_of(panels[k], probes_of(other))) {
        return Problem{k,
                       fmt::format("panels '{}' and '{}' overlap", panels[other].id, panels[k].id)};
      }
    }
  }
  return std::nullopt;
}

void PanelLayout::Validate() const {
  if (const std::optional<Problem> problem = FirstProblem()) {
    throw InvalidArgumentError(problem->message);
  }
}

PanelLayout RingSectorLayout(const std::vector<double>& ring_radii_m,
                             const std::vector<int>& sectors_per_ring, double start_azimuth_rad,
                             const std::vector<Eigen::Vector2d>& adjuster_fractions) {
  if (ring_radii_m.size() != sectors_per_ring.size() + 1 || sectors_per_ring.empty()) {
    throw InvalidArgumentError(
        "ring radii", fmt::format("one more than the rings ({})", sectors_per_ring.size() + 1),
        fmt::format("{}", ring_radii_m.size()));
  }
  if (!(ring_radii_m[0] >= 0)) {
    throw InvalidArgumentError("innermost ring radius", ">= 0 m",
                               fmt::format("{} m", ring_radii_m[0]));
  }
  for (std::size_t k = 0; k + 1 < ring_radii_m.size(); ++k) {
    if (!(ring_radii_m[k + 1] > ring_radii_m[k])) {
      throw InvalidArgumentError(
          "ring radii", "ascending",
          fmt::format("{} m after {} m", ring_radii_m[k + 1], ring_radii_m[k]));
    }
  }
  for (const Eigen::Vector2d& f : adjuster_fractions) {
    if (!(f.minCoeff() >= 0 && f.maxCoeff() <= 1)) {
      throw InvalidArgumentError("adjuster fractions", "in [0, 1]",
                                 fmt::format("({}, {})", f.x(), f.y()));
    }
  }
  if (adjuster_fractions.size() > static_cast<std::size_t>(kMaxSectorAdjusters)) {
    throw InvalidArgumentError("adjuster fractions", fmt::format("at most {}", kMaxSectorAdjusters),
                               fmt::format("{}", adjuster_fractions.size()));
  }
  // Checked before any panel is made: the counts multiply, and a file may ask for billions.
  std::int64_t panel_count = 0;
  for (std::size_t ring = 0; ring < sectors_per_ring.size(); ++ring) {
    if (sectors_per_ring[ring] < 1) {
      throw InvalidArgumentError(fmt::format("sectors of ring {}", ring + 1), ">= 1",
                                 fmt::format("{}", sectors_per_ring[ring]));
    }
    panel_count += sectors_per_ring[ring];
  }
  const auto adjuster_count = panel_count * static_cast<std::int64_t>(adjuster_fractions.size());
  if (panel_count > kMaxLayoutPanels || adjuster_count > kMaxLayoutAdjusters) {
    throw InvalidArgumentError(
        "rings × sectors",
        fmt::format("at most {} panels and {} adjusters", kMaxLayoutPanels, kMaxLayoutAdjusters),
        fmt::format("{} panels of {} adjusters each", panel_count, adjuster_fractions.size()));
  }
  PanelLayout layout;
  layout.panels.reserve(static_cast<std::size_t>(panel_count));
  for (std::size_t ring = 0; ring < sectors_per_ring.size(); ++ring) {
    const int sectors = sectors_per_ring[ring];
    for (int k = 0; k < sectors; ++k) {
      Panel panel;
      panel.id = fmt::format("R{}S{}", ring + 1, k + 1);
      RingSector& s = panel.sector;
      s.inner_radius_m = ring_radii_m[ring];
      s.outer_radius_m = ring_radii_m[ring + 1];
      s.start_azimuth_rad = start_azimuth_rad + kTwoPi * k / sectors;
      s.end_azimuth_rad = start_azimuth_rad + kTwoPi * (k + 1) / sectors;
      for (const Eigen::Vector2d& f : adjuster_fractions) {
        const double r = s.inner_radius_m + f.x() * (s.outer_radius_m - s.inner_radius_m);
        const double az = s.start_azimuth_rad + f.y() * (s.end_azimuth_rad - s.start_azimuth_rad);
        const Eigen::Vector2d at = r * Eigen::Vector2d(std::cos(az), std::sin(az));
        // At inner radius 0 the two inner corners are one point: one adjuster there.
        if (std::any_of(
                panel.adjusters.begin(), panel.adjusters.end(),
                [&](const PanelAdjuster& a) { return (a.position_m - at).norm() < 1e-9; })) {
          continue;
        }
        panel.adjusters.push_back({fmt::format("A{}", panel.adjusters.size() + 1), at});
      }
      layout.panels.push_back(std::move(panel));
    }
  }
  return layout;
}

const char* PanelReferenceName(PanelReference reference) {
  return reference == PanelReference::kDesign ? "design" : "best_fit";
}

const char* PanelParameterName(int parameter) {
  static const char* const kNames[] = {"piston", "tilt_x", "tilt_y", "bending"};
  return parameter >= 0 && parameter < 4 ? kNames[parameter] : "?";
}

const char* Sigma0SourceName(Sigma0Source source) {
  static const char* const kNames[] = {"a_priori", "pooled", "panel"};  // in the enum's order
  return EnumName<Sigma0Source::kOwnPanel>(kNames, source, "pooled");
}

namespace {

// One panel's design row: 1, u, v [, u² + v²].
Eigen::RowVectorXd DesignRow(const Eigen::Vector2d& uv, int parameters) {
  Eigen::RowVectorXd row(parameters);
  row.head<3>() << 1, uv.x(), uv.y();
  if (parameters > 3) row(3) = uv.squaredNorm();
  return row;
}

struct PanelSolve {
  std::vector<int> points;              // Input indices.
  Eigen::MatrixXd unscaled_covariance;  // N⁻¹.
  double weighted_square_sum = 0;
};

// The weighted least-squares fit of one panel; leaves `fit` undetermined with the reason when
// the points do not determine the parameters.
PanelSolve SolvePanel(const std::vector<int>& members, const std::vector<PanelPoint>& points,
                      const std::vector<Eigen::Vector2d>& uv, bool weighted, int parameters,
                      PanelFit& fit) {
  PanelSolve solve;
  solve.points = members;
  const int n = static_cast<int>(members.size());
  fit.points = n;
  if (n < parameters + 1) {
    fit.undetermined_reason =
        fmt::format("{} point{} inside; a fit of {} parameters needs at least {}", n,
                    n == 1 ? "" : "s", parameters, parameters + 1);
    return solve;
  }
  Eigen::MatrixXd a(n, parameters);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    const PanelPoint& p = points[members[i]];
    const double root_weight = weighted ? 1 / p.sigma_m : 1.0;
    a.row(i) = root_weight * DesignRow(uv[members[i]], parameters);
    d(i) = root_weight * p.deviation_m;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(kRankThreshold);
  if (qr.rank() < parameters) {
    // The parameters that move along the design matrix's null space are the undetermined ones.
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    lu.setThreshold(kRankThreshold);
    const Eigen::MatrixXd kernel = lu.kernel();
    std::vector<std::string> names;
    for (int j = 0; j < parameters; ++j) {
      if (kernel.row(j).cwiseAbs().maxCoeff() > 1e-6 * kernel.cwiseAbs().maxCoeff()) {
        names.push_back(PanelParameterName(j));
      }
    }
    fit.undetermined_reason = fmt::format(
        "its {} points are collinear or coincident: {} not separable", n, fmt::join(names, ", "));
    return solve;
  }
  fit.determined = true;
  fit.parameters = qr.solve(d);
  fit.redundancy = n - parameters;
  const Eigen::MatrixXd normal = a.transpose() * a;
  solve.unscaled_covariance =
      normal.ldlt().solve(Eigen::MatrixXd::Identity(parameters, parameters));
  const Eigen::VectorXd v = d - a * fit.parameters;
  solve.weighted_square_sum = v.squaredNorm();
  fit.sigma0 = std::sqrt(solve.weighted_square_sum / fit.redundancy);
  return solve;
}

PanelFigures FiguresOf(const std::vector<double>& squares_normal,
                       const std::vector<double>& squares_half_path) {
  PanelFigures f;
  f.points = static_cast<int>(squares_normal.size());
  if (f.points == 0) return f;
  const auto rms = [&](const std::vector<double>& squares) {
    return std::sqrt(
        std::max(0.0, std::accumulate(squares.begin(), squares.end(), 0.0) / f.points));
  };
  f.rms_normal_m = rms(squares_normal);
  f.rms_half_path_m = rms(squares_half_path);
  f.sigma_rms_normal_m = f.rms_normal_m / std::sqrt(2.0 * f.points);
  f.sigma_rms_half_path_m = f.rms_half_path_m / std::sqrt(2.0 * f.points);
  return f;
}

}  // namespace

PanelAnalysis AnalysePanels(const MeasuredPoints& points, const Paraboloid& reference,
                            const Paraboloid& layout_axes, const PanelOptions& options,
                            const std::set<std::string>& exclude,
                            const std::vector<double>& ruze_frequencies_hz) {
  options.layout.Validate();
  if (!(options.thread_pitch_m > 0) || !std::isfinite(options.thread_pitch_m)) {
    throw InvalidArgumentError("thread pitch", "> 0 m",
                               fmt::format("{} m", options.thread_pitch_m));
  }
  for (double f : ruze_frequencies_hz) {
    if (!(f > 0) || !std::isfinite(f)) {
      throw InvalidArgumentError("Ruze frequency", "> 0 Hz", fmt::format("{} Hz", f));
    }
  }
  PanelAnalysis out;
  out.reference = reference;
  out.layout_axes = WithDataAzimuth(layout_axes);
  out.layout = options.layout;
  out.reference_kind = options.reference;
  out.layout_source = options.layout_source;
  out.thread_pitch_m = options.thread_pitch_m;
  out.bending = options.bending;
  const std::vector<Panel>& panels = options.layout.panels;
  const int parameters = options.bending ? 4 : 3;
  out.weighted_by_covariances =
      options.use_point_covariances && !points.empty() &&
      std::all_of(points.begin(), points.end(), [](const auto& p) { return p.covariance_m2; });

  // Assign the points and find their deviations, σ, (u, v) and half-path factors.
  out.points.resize(points.size());
  std::vector<Eigen::Vector2d> uv(points.size(), Eigen::Vector2d::Zero());
  std::vector<double> half_path_factor(points.size(), 1.0);
  std::vector<std::vector<int>> members(panels.size());
  std::vector<Eigen::Vector2d> centres;
  for (const Panel& panel : panels) centres.push_back(panel.Centre());
  // The first panel holding a point, as `PanelAt`, among those the index finds near it.
  const PanelIndex index(panels, std::vector<bool>(panels.size(), true));  // validated above
  std::vector<int> holding;
  const auto panel_at = [&](const Eigen::Vector2d& xy) {
    index.Holding(xy, holding);
    for (const int k : holding) {
      if (panels[k].Contains(xy)) return k;
    }
    return -1;
  };
  const double f = reference.focal_length_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    PanelPoint& p = out.points[i];
    const Eigen::Vector2d xy = out.layout_axes.ToDish(points[i].position_m).head<2>();
    const SurfaceDeviation deviation = DeviationFrom(reference, points[i].position_m);
    p.deviation_m = p.residual_after_m = deviation.normal_m;
    half_path_factor[i] = 1 / std::sqrt(1 + std::pow(deviation.radius_m / (2 * f), 2));
    p.panel = panel_at(xy);
    if (out.weighted_by_covariances) {
      p.sigma_m = NormalSigma(reference, points[i]).value_or(0.0);
      if (!(p.sigma_m > 0)) {
        throw InvalidArgumentError(fmt::format("covariance of point '{}'", points[i].id),
                                   "a variance > 0 m² along the surface normal",
                                   fmt::format("{} m²", p.sigma_m));
      }
    }
    if (exclude.count(points[i].id)) continue;
    if (p.panel < 0) {
      ++out.points_outside;
      continue;
    }
    p.used = true;
    uv[i] = xy - centres[p.panel];
    members[p.panel].push_back(static_cast<int>(i));
  }

  // Fit each panel, then scale the covariances by the chosen σ0.
  std::vector<PanelSolve> solves;
  double pooled_sum = 0;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    PanelFit fit;
    fit.panel_id = panels[k].id;
    fit.centre_m = centres[k];
    solves.push_back(
        SolvePanel(members[k], out.points, uv, out.weighted_by_covariances, parameters, fit));
    if (fit.determined) {
      pooled_sum += solves.back().weighted_square_sum;
      out.pooled_redundancy += fit.redundancy;
    }
    out.panels.push_back(std::move(fit));
  }
  if (out.pooled_redundancy > 0) out.pooled_sigma0 = std::sqrt(pooled_sum / out.pooled_redundancy);

  std::vector<double> before_n, before_h, residual_n, residual_h, predicted_n, predicted_h;
  int undetermined = 0;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    PanelFit& fit = out.panels[k];
    const PanelSolve& solve = solves[k];
    Eigen::Matrix3d rigid_covariance = Eigen::Matrix3d::Zero();
    if (fit.determined) {
      double scale = 1.0;
      if (out.weighted_by_covariances) {
        fit.sigma0_source = Sigma0Source::kAPriori;
      } else if (options.per_panel_sigma0 &&
                 fit.redundancy >= options.min_redundancy_for_own_sigma0) {
        fit.sigma0_source = Sigma0Source::kOwnPanel;
        scale = fit.sigma0 * fit.sigma0;
      } else {
        fit.sigma0_source = Sigma0Source::kPooled;
        scale = out.pooled_sigma0 * out.pooled_sigma0;
      }
      fit.covariance = scale * solve.unscaled_covariance;
      for (int j = 0; j < parameters; ++j) {
        fit.standard_errors.push_back(std::sqrt(std::max(0.0, fit.covariance(j, j))));
      }
      rigid_covariance = fit.covariance.topLeftCorner<3, 3>();
      for (const PanelAdjuster& a : panels[k].adjusters) {
        const Eigen::Vector3d g(1.0, a.position_m.x() - fit.centre_m.x(),
                                a.position_m.y() - fit.centre_m.y());
        AdjusterSetting s;
        s.id = a.id;
        s.position_m = a.position_m;
        s.correction_m = -g.dot(fit.parameters.head<3>());
        s.sigma_m = std::sqrt(std::max(0.0, g.dot(rigid_covariance * g)));
        s.turns = s.correction_m / options.thread_pitch_m;
        s.sigma_turns = s.sigma_m / options.thread_pitch_m;
        fit.adjusters.push_back(s);
      }
    } else {
      ++undetermined;
    }
    double fit_square_sum = 0;
    for (int i : solve.points) {
      PanelPoint& p = out.points[i];
      double motion_variance = 0;
      if (fit.determined) {
        const Eigen::RowVectorXd row = DesignRow(uv[i], parameters);
        fit_square_sum += std::pow(p.deviation_m - row.dot(fit.parameters), 2);
        const Eigen::Vector3d g = row.head<3>().transpose();
        p.residual_after_m = p.deviation_m - g.dot(fit.parameters.head<3>());
        motion_variance = g.dot(rigid_covariance * g);
      }
      const double k2 = half_path_factor[i] * half_path_factor[i];
      before_n.push_back(p.deviation_m * p.deviation_m);
      before_h.push_back(k2 * before_n.back());
      residual_n.push_back(p.residual_after_m * p.residual_after_m);
      residual_h.push_back(k2 * residual_n.back());
      predicted_n.push_back(residual_n.back() + 2 * motion_variance);
      predicted_h.push_back(k2 * predicted_n.back());
    }
    if (fit.determined) fit.rms_residual_m = std::sqrt(fit_square_sum / fit.points);
  }
  out.before = FiguresOf(before_n, before_h);
  out.residual = FiguresOf(residual_n, residual_h);
  out.predicted = FiguresOf(predicted_n, predicted_h);
  for (double frequency : ruze_frequencies_hz) {
    PanelRuze r;
    r.frequency_hz = frequency;
    const RuzeLoss before = RuzeAt(frequency, out.before.rms_half_path_m);
    const RuzeLoss after = RuzeAt(frequency, out.predicted.rms_half_path_m);
    r.valid_before = before.valid;
    r.gain_factor_before = before.gain_factor;
    r.loss_db_before = before.loss_db;
    r.valid_after = after.valid;
    r.gain_factor_after = after.gain_factor;
    r.loss_db_after = after.loss_db;
    out.ruze.push_back(r);
  }
  if (out.points_outside > 0) {
    out.warnings.push_back(
        fmt::format("{} point{} lie in no panel and are left out of the panel figures",
                    out.points_outside, out.points_outside == 1 ? "" : "s"));
  }
  if (undetermined > 0) {
    out.warnings.push_back(fmt::format(
        "{} of {} panels are undetermined and get no settings (their points count as they are)",
        undetermined, panels.size()));
  }
  if (!out.weighted_by_covariances && options.use_point_covariances &&
      std::any_of(points.begin(), points.end(), [](const auto& p) { return p.covariance_m2; })) {
    out.warnings.push_back(
        "some points carry no covariance: all are weighted alike, σ0 estimated from the panels");
  }
  return out;
}

PanelAnalysis AnalysePanels(const SurfaceAnalysis& analysis, const MeasuredPoints& points,
                            const PanelOptions& options, const std::set<std::string>& exclude,
                            const std::vector<double>& ruze_frequencies_hz) {
  const Paraboloid& reference = options.reference == PanelReference::kBestFit
                                    ? analysis.best_fit.paraboloid
                                : analysis.construction_axes ? analysis.construction_axes->design
                                                             : analysis.best_fit_axes.design;
  const Paraboloid& layout_axes =
      analysis.construction_axes ? analysis.construction_axes->design : reference;
  return AnalysePanels(points, reference, layout_axes, options, exclude, ruze_frequencies_hz);
}

}  // namespace rtcal::surface
