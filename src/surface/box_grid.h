#pragma once

/// \file
/// A uniform grid over axis-aligned boxes in the plane: which boxes may meet a box or hold a
/// point, without testing every box. The panel layouts use it, so that a layout of tens of
/// thousands of panels (Arecibo had 38,778) is checked for overlaps, and a million points are
/// assigned to their panels, in time near-linear in their number instead of panels² or
/// points × panels.
///
/// Written here because none of rtcal's dependencies offers a box index (OpenCV's FLANN indexes
/// points; Boost.Geometry's R-tree would bring Boost in for this alone), nor does rtcal (measure's
/// PointGrid holds points, each in one cell; a box spans several), and a grid suits panels,
/// whose sizes vary little across a dish. Ring sectors, which are thin or curved in x and y,
/// are indexed by their rectangles in (radius, azimuth) in a grid of their own.

#include <vector>

#include <Eigen/Geometry>

namespace rtcal::surface {

class BoxGrid {
 public:
  /// Indexes `boxes` by their position in the vector. An empty box (Eigen's default, or one with
  /// a bound that is not finite) is never found. The cells are the boxes' median width and
  /// height, at most 4 per box, made coarser where large boxes would be entered in too many.
  explicit BoxGrid(std::vector<Eigen::AlignedBox2d> boxes);

  /// Indices, ascending, of the boxes that meet `box` (boundaries touching count).
  std::vector<int> Meeting(const Eigen::AlignedBox2d& box) const;
  /// Indices, ascending, of the boxes that hold `point` (boundaries included).
  std::vector<int> Holding(const Eigen::Vector2d& point) const;
  /// The same, appended to `out` as found: unsorted, a box that spans several cells once from
  /// each (for callers that gather from several queries and sort once).
  void AppendMeeting(const Eigen::AlignedBox2d& box, std::vector<int>& out) const;
  void AppendHolding(const Eigen::Vector2d& point, std::vector<int>& out) const;

  const Eigen::AlignedBox2d& box(int index) const { return boxes_[index]; }
  int size() const { return static_cast<int>(boxes_.size()); }

 private:
  struct CellRange {
    int x0, x1, y0, y1;  // inclusive
  };
  CellRange CellsOf(const Eigen::AlignedBox2d& box) const;
  // Appends the boxes of the cells of `cells` that pass `keep` to `out`.
  template <typename Keep>
  void Gather(const CellRange& cells, Keep&& keep, std::vector<int>& out) const;

  std::vector<Eigen::AlignedBox2d> boxes_;
  Eigen::AlignedBox2d extent_;
  Eigen::Vector2d cell_size_ = Eigen::Vector2d::Ones();
  int columns_ = 1;
  int rows_ = 1;
  // The boxes of cell (x, y) are entries_[first_[c] .. first_[c + 1]), c = y·columns_ + x, each
  // cell's ascending.
  std::vector<int> first_;
  std::vector<int> entries_;
};

/// `indices` sorted, each once: the answer of several `Append…` queries.
void SortOnce(std::vector<int>& indices);

}  // namespace rtcal::surface
