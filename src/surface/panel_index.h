#pragma once

/// \file
/// Which panels of a layout may hold a point or overlap another panel, found without testing
/// every panel: ring sectors by their rectangles in (radius, azimuth), where thin wedges and full
/// rings are as compact as they are in the dish's own terms, and polygons by their boxes in
/// (x, y). Every panel that holds a point or overlaps a panel is among the candidates; the
/// callers test the candidates themselves (`Panel::Contains`).

#include <vector>

#include <Eigen/Geometry>

#include "rtcal/surface/panels.h"

#include "box_grid.h"

namespace rtcal::surface {

class PanelIndex {
 public:
  /// Indexes the panels marked usable: finite numbers and a shape without a problem (the others
  /// are never candidates).
  PanelIndex(const std::vector<Panel>& panels, const std::vector<bool>& usable);

  /// Indices, ascending, of the usable panels other than `panel` that may overlap it (in the
  /// same radii and azimuths, or with meeting boxes), into `out` (its storage reused).
  void Near(int panel, std::vector<int>& out) const;
  /// Indices, ascending, of the usable panels that may hold `xy_m`, into `out`.
  void Holding(const Eigen::Vector2d& xy_m, std::vector<int>& out) const;

 private:
  // The boxes in (x, y) and in (radius, azimuth) a panel's search queries with.
  struct Query {
    Eigen::AlignedBox2d cartesian;
    std::vector<Eigen::AlignedBox2d> polar;
  };
  static Query QueryOf(const Panel& panel);
  // `found[from…]` from box to panel indices, by `owner`.
  static void ToPanels(std::vector<int>& found, std::size_t from, const std::vector<int>& owner);

  std::vector<bool> usable_;
  std::vector<Query> queries_;
  std::vector<int> polygon_of_box_;  // the panel of each box of polygons_
  std::vector<int>
      sector_of_box_;  // the panel of each box of sectors_ (a sector across azimuth 0 has two)
  BoxGrid polygons_;
  BoxGrid sectors_;
};

/// The axis-aligned box of a usable panel in the dish's (x, y): a polygon's vertices; a ring
/// sector's corners and the points where its outer arc crosses an axis. Slightly larger than
/// the panel, so that it holds every point `Panel::Contains` accepts.
Eigen::AlignedBox2d BoundingBox(const Panel& panel);

}  // namespace rtcal::surface
