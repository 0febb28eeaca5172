#pragma once

// A uniform grid over 2-D points (one image's dots, in pixels or in normalised image
// coordinates) for the look-ups of the matching: the points within a radius of a position, and
// the points within a band about a segment (an epipolar line). Cells about as many as points, so
// a look-up costs a few cells whatever the image's size.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace rtcal::measure::internal {

class PointGrid {
 public:
  PointGrid() = default;

  /// Indexes `points` (those with `use[i]` true); `min_cell` bounds the cell size from below
  /// (the look-up radius, so a disk touches at most 2 × 2 cells).
  PointGrid(const std::vector<Eigen::Vector2d>& points, const std::vector<char>& use,
            double min_cell)
      : points_(&points) {
    Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300);
    Eigen::Vector2d high = -low;
    int used = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!use[i]) continue;
      low = low.cwiseMin(points[i]);
      high = high.cwiseMax(points[i]);
      ++used;
    }
    if (used == 0) return;
    const Eigen::Vector2d extent = (high - low).cwiseMax(min_cell);
    cell_ = std::max(min_cell, std::sqrt(extent.prod() / used));
    origin_ = low;
    columns_ = static_cast<int>(extent.x() / cell_) + 1;
    rows_ = static_cast<int>(extent.y() / cell_) + 1;
    start_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) ++start_[Cell(points[i]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    index_.resize(used);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) index_[fill[Cell(points[i])]++] = static_cast<int>(i);
    stamp_.assign(start_.size() - 1, 0);
  }

  /// Calls `visit(i, distance)` for every indexed point within `radius` of `at`.
  template <typename Visit>
  void ForEachWithin(const Eigen::Vector2d& at, double radius, Visit&& visit) const {
    if (index_.empty()) return;
    ForEachCell(at, radius, [&](std::size_t cell) {
      for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
        const int i = index_[k];
        const double d = ((*points_)[i] - at).norm();
        if (d <= radius) visit(i, d);
      }
    });
  }

  /// Calls `visit(i, distance from the line, parameter along it in [0, 1])` once for every
  /// indexed point within `half_width` of the segment a → b.
  template <typename Visit>
  void ForEachNearSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width,
                          Visit&& visit) const {
    if (index_.empty()) return;
    const Eigen::Vector2d ab = b - a;
    const double length = ab.norm();
    if (!(length < 1e12)) return;  // not finite
    const Eigen::Vector2d along = length > 0 ? Eigen::Vector2d(ab / length) : Eigen::Vector2d(1, 0);
    const double step = 0.5 * cell_;
    const double reach = half_width + 0.5 * step;
    // Only the stretch of the segment over the grid (grown by the reach) is sampled: an
    // epipolar segment can run far beyond the image, and sampling all of it would cost
    // length / step look-ups of the edge cells.
    double s_low = 0.0, s_high = length;
    const Eigen::Vector2d low = origin_ - Eigen::Vector2d::Constant(reach);
    const Eigen::Vector2d high =
        origin_ + cell_ * Eigen::Vector2d(columns_, rows_) + Eigen::Vector2d::Constant(reach);
    for (int axis = 0; axis < 2; ++axis) {
      if (along[axis] == 0.0) {
        if (a[axis] < low[axis] || a[axis] > high[axis]) return;
        continue;
      }
      double t0 = (low[axis] - a[axis]) / along[axis];
      double t1 = (high[axis] - a[axis]) / along[axis];
      if (t0 > t1) std::swap(t0, t1);
      s_low = std::max(s_low, t0);
      s_high = std::min(s_high, t1);
    }
    if (!(s_low <= s_high)) return;
    const long samples = static_cast<long>((s_high - s_low) / step) + 1;
    ++generation_;
    for (long s = 0; s <= samples; ++s) {
      const Eigen::Vector2d at = a + along * std::min(s_high, s_low + s * step);
      ForEachCell(at, reach, [&](std::size_t cell) {
        if (stamp_[cell] == generation_) return;
        stamp_[cell] = generation_;
        for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
          const int i = index_[k];
          const Eigen::Vector2d ap = (*points_)[i] - a;
          const double t = length > 0 ? ap.dot(along) / length : 0.0;
          const double d = std::abs(ap.x() * along.y() - ap.y() * along.x());
          if (d <= half_width && t >= 0.0 && t <= 1.0) visit(i, d, t);
        }
      });
    }
  }

 private:
  // Calls `visit(cell)` for every cell of the square of half side `reach` about `at`, row by row.
  template <typename Visit>
  void ForEachCell(const Eigen::Vector2d& at, double reach, Visit&& visit) const {
    const auto [c0, r0] = Clamped(at - Eigen::Vector2d::Constant(reach));
    const auto [c1, r1] = Clamped(at + Eigen::Vector2d::Constant(reach));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) visit(static_cast<std::size_t>(r) * columns_ + c);
    }
  }
  std::size_t Cell(const Eigen::Vector2d& p) const {
    const auto [c, r] = Clamped(p);
    return static_cast<std::size_t>(r) * columns_ + c;
  }
  std::pair<int, int> Clamped(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin_) / cell_;
    auto clamp = [](double v, int n) {
      if (!(v >= 0)) return 0;  // negative or NaN
      return v >= n - 1 ? n - 1 : static_cast<int>(v);
    };
    return {clamp(q.x(), columns_), clamp(q.y(), rows_)};
  }

  const std::vector<Eigen::Vector2d>* points_ = nullptr;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<int> start_;
  std::vector<int> index_;
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t generation_ = 0;
};

}  // namespace rtcal::measure::internal
