#include "panel_index.h"

#include <algorithm>
#include <cmath>

#include "rtcal/core/units.h"

namespace rtcal::surface {
namespace {

constexpr double kTwoPi = 2 * kPi;
// Slack on the boxes, metres per metre of the panel's size and radians: they must hold every
// point `Panel::Contains` accepts, which allows rounding-sized angles.
constexpr double kSlack = 1e-9;

Eigen::AlignedBox2d Box(double x0, double y0, double x1, double y1) {
  return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
}

// The (radius, azimuth) rectangles of radii [r0, r1] and azimuths from `start` through
// `width` (≥ 0): azimuths in [0, 2π), so a span across azimuth 0 is two rectangles, and each
// near 0 or 2π once more a turn away, so that a point's azimuth rounded to either side of the
// seam still meets it.
std::vector<Eigen::AlignedBox2d> PolarBoxes(double r0, double r1, double start, double width) {
  std::vector<Eigen::AlignedBox2d> out;
  if (width >= kTwoPi) {
    out.push_back(Box(r0, -kSlack, r1, kTwoPi + kSlack));
  } else {
    double a = std::fmod(start, kTwoPi);
    if (a < 0) a += kTwoPi;
    if (a >= kTwoPi) a = 0;
    const double end = a + width;
    out.push_back(Box(r0, a - kSlack, r1, std::min(end, kTwoPi) + kSlack));
    if (end > kTwoPi) out.push_back(Box(r0, -kSlack, r1, end - kTwoPi + kSlack));
  }
  const std::size_t spans = out.size();
  for (std::size_t k = 0; k < spans; ++k) {
    const Eigen::AlignedBox2d box = out[k];
    const Eigen::Vector2d turn(0, kTwoPi);
    if (box.min().y() <= kSlack) out.emplace_back(box.min() + turn, box.max() + turn);
    if (box.max().y() >= kTwoPi - kSlack) out.emplace_back(box.min() - turn, box.max() - turn);
  }
  return out;
}

// The radii and azimuths of a box in (x, y), a little larger: all azimuths where it holds the
// origin.
std::vector<Eigen::AlignedBox2d> PolarBoxesOf(const Eigen::AlignedBox2d& box) {
  double outer = 0;
  for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                            Eigen::AlignedBox2d::TopLeft, Eigen::AlignedBox2d::TopRight}) {
    outer = std::max(outer, box.corner(corner).norm());
  }
  outer = outer * (1 + kSlack) + kSlack;
  if (box.contains(Eigen::Vector2d::Zero())) return PolarBoxes(0, outer, 0, kTwoPi);
  // Seen from the origin, which is outside, the box spans less than a half turn about the
  // azimuth of its centre.
  const Eigen::Vector2d centre = box.center();
  const double middle = std::atan2(centre.y(), centre.x());
  double low = 0, high = 0;
  for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                            Eigen::AlignedBox2d::TopLeft, Eigen::AlignedBox2d::TopRight}) {
    const Eigen::Vector2d c = box.corner(corner);
    const double d = std::remainder(std::atan2(c.y(), c.x()) - middle, kTwoPi);
    low = std::min(low, d);
    high = std::max(high, d);
  }
  const double inner = std::max(0.0, box.exteriorDistance(Eigen::Vector2d::Zero()) * (1 - kSlack));
  return PolarBoxes(inner, outer, middle + low - kSlack, high - low + 2 * kSlack);
}

}  // namespace

Eigen::AlignedBox2d BoundingBox(const Panel& panel) {
  Eigen::AlignedBox2d box;
  box.setEmpty();
  double scale = 1;
  if (panel.shape == Panel::Shape::kPolygon) {
    for (const Eigen::Vector2d& v : panel.polygon_m) {
      box.extend(v);
      scale = std::max(scale, v.cwiseAbs().maxCoeff());
    }
  } else {
    const RingSector& s = panel.sector;
    const double width = s.end_azimuth_rad - s.start_azimuth_rad;
    const double ro = s.outer_radius_m;
    scale = std::max(scale, ro);
    const auto at = [](double r, double a) {
      return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    };
    if (width >= kTwoPi) {
      box = Box(-ro, -ro, ro, ro);
    } else {
      const double start = std::fmod(s.start_azimuth_rad, kTwoPi);  // in (−2π, 2π)
      for (const double r : {s.inner_radius_m, ro}) {
        box.extend(at(r, start));
        box.extend(at(r, start + width));
      }
      const double quarter = kPi / 2;
      const int last = static_cast<int>(std::floor((start + width) / quarter));
      for (int m = static_cast<int>(std::ceil(start / quarter)); m <= last; ++m) {
        box.extend(at(ro, m * quarter));
      }
    }
  }
  const Eigen::Vector2d slack = Eigen::Vector2d::Constant(kSlack * scale);
  return {box.min() - slack, box.max() + slack};
}

PanelIndex::Query PanelIndex::QueryOf(const Panel& panel) {
  Query q;
  q.cartesian = BoundingBox(panel);
  if (panel.shape == Panel::Shape::kPolygon) {
    q.polar = PolarBoxesOf(q.cartesian);
  } else {
    const RingSector& s = panel.sector;
    const double slack = kSlack * (1 + s.outer_radius_m);
    q.polar = PolarBoxes(s.inner_radius_m - slack, s.outer_radius_m + slack, s.start_azimuth_rad,
                         s.end_azimuth_rad - s.start_azimuth_rad);
  }
  return q;
}

PanelIndex::PanelIndex(const std::vector<Panel>& panels, const std::vector<bool>& usable)
    : usable_(usable),
      queries_([&] {
        std::vector<Query> out(panels.size());
        for (std::size_t k = 0; k < panels.size(); ++k) {
          if (usable[k]) out[k] = QueryOf(panels[k]);
        }
        return out;
      }()),
      polygons_([&] {
        std::vector<Eigen::AlignedBox2d> boxes;
        for (std::size_t k = 0; k < panels.size(); ++k) {
          if (!usable[k] || panels[k].shape != Panel::Shape::kPolygon) continue;
          boxes.push_back(queries_[k].cartesian);
          polygon_of_box_.push_back(static_cast<int>(k));
        }
        return BoxGrid(std::move(boxes));
      }()),
      sectors_([&] {
        std::vector<Eigen::AlignedBox2d> boxes;
        for (std::size_t k = 0; k < panels.size(); ++k) {
          if (!usable[k] || panels[k].shape != Panel::Shape::kRingSector) continue;
          for (const Eigen::AlignedBox2d& box : queries_[k].polar) {
            boxes.push_back(box);
            sector_of_box_.push_back(static_cast<int>(k));
          }
        }
        return BoxGrid(std::move(boxes));
      }()) {}

void PanelIndex::ToPanels(std::vector<int>& found, std::size_t from,
                          const std::vector<int>& owner) {
  for (std::size_t i = from; i < found.size(); ++i) found[i] = owner[found[i]];
}

void PanelIndex::Near(int panel, std::vector<int>& out) const {
  out.clear();
  if (!usable_[panel]) return;
  const Query& q = queries_[panel];
  polygons_.AppendMeeting(q.cartesian, out);
  ToPanels(out, 0, polygon_of_box_);
  const std::size_t sectors_from = out.size();
  for (const Eigen::AlignedBox2d& polar : q.polar) sectors_.AppendMeeting(polar, out);
  ToPanels(out, sectors_from, sector_of_box_);
  SortOnce(out);
  out.erase(std::remove(out.begin(), out.end(), panel), out.end());
}

void PanelIndex::Holding(const Eigen::Vector2d& xy_m, std::vector<int>& out) const {
  out.clear();
  if (!xy_m.allFinite()) return;
  polygons_.AppendHolding(xy_m, out);
  ToPanels(out, 0, polygon_of_box_);
  const std::size_t sectors_from = out.size();
  const double r = xy_m.norm();
  if (r == 0) {
    // The centre is in every sector from radius 0, whatever its azimuths.
    sectors_.AppendMeeting(Box(0, -kTwoPi, 0, 2 * kTwoPi), out);
  } else {
    const double a = std::atan2(xy_m.y(), xy_m.x());
    sectors_.AppendHolding({r, a < 0 ? a + kTwoPi : a}, out);
  }
  ToPanels(out, sectors_from, sector_of_box_);
  SortOnce(out);
}

}  // namespace rtcal::surface
