#include "box_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rtcal::surface {
namespace {

// Entries per box beyond which the grid is made coarser: large boxes (a full ring around the
// others) would otherwise be entered in most cells each.
constexpr double kEntriesPerBox = 8;

bool Usable(const Eigen::AlignedBox2d& box) {
  return !box.isEmpty() && box.min().allFinite() && box.max().allFinite();
}

// The cell of a coordinate `offset` from the grid's edge; outside the grid, or NaN (an extent
// too large for doubles), clamped to its edge.
int Cell(double offset, double cell, int count) {
  const double t = offset / cell;
  if (!(t >= 0)) return 0;
  if (t >= count) return count - 1;
  return static_cast<int>(t);
}

// Columns (or rows) of `cell` across `size`, 1 … `most`.
int Count(double size, double cell, double most) {
  const double count = std::ceil(size / cell);
  return count >= 1 ? static_cast<int>(std::min(count, most)) : 1;
}

}  // namespace

BoxGrid::BoxGrid(std::vector<Eigen::AlignedBox2d> boxes) : boxes_(std::move(boxes)) {
  extent_.setEmpty();
  std::int64_t usable = 0;
  for (Eigen::AlignedBox2d& box : boxes_) {
    if (!Usable(box)) {
      box.setEmpty();
      continue;
    }
    extent_.extend(box);
    ++usable;
  }
  if (usable == 0) {
    first_.assign(2, 0);
    return;
  }
  // Cells of the boxes' median width and height (a grid of thin boxes is as thin), at most 4 per
  // box, coarser while the boxes would need more than kEntriesPerBox entries each.
  const Eigen::Vector2d size = extent_.sizes();
  const double most = 4.0 * static_cast<double>(usable);
  Eigen::Vector2d cell;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> sides;
    sides.reserve(static_cast<std::size_t>(usable));
    for (const Eigen::AlignedBox2d& box : boxes_) {
      if (!box.isEmpty()) sides.push_back(box.sizes()(axis));
    }
    std::nth_element(sides.begin(), sides.begin() + sides.size() / 2, sides.end());
    cell(axis) = sides[sides.size() / 2];
    // Boxes without extent (points): cells as if the boxes filled the extent's side.
    if (!(cell(axis) > 0)) cell(axis) = size(axis) / std::sqrt(static_cast<double>(usable));
    if (!(cell(axis) > 0) || !std::isfinite(cell(axis))) {
      cell(axis) = std::numeric_limits<double>::infinity();
    }
  }
  const auto lay_out = [&] {
    columns_ = Count(size.x(), cell.x(), most);
    rows_ = Count(size.y(), cell.y(), most);
    cell_size_ = {size.x() > 0 ? size.x() / columns_ : 1.0, size.y() > 0 ? size.y() / rows_ : 1.0};
  };
  const auto entries = [&] {
    std::int64_t total = 0;
    for (const Eigen::AlignedBox2d& box : boxes_) {
      if (box.isEmpty()) continue;
      const CellRange c = CellsOf(box);
      total += std::int64_t{c.x1 - c.x0 + 1} * (c.y1 - c.y0 + 1);
    }
    return total;
  };
  lay_out();
  while (std::int64_t{columns_} * rows_ > most) {
    cell *= 2;
    lay_out();
  }
  while (std::int64_t{columns_} * rows_ > 1 &&
         entries() > kEntriesPerBox * static_cast<double>(usable) + columns_ * rows_) {
    cell *= 2;
    lay_out();
  }

  // Count, then place, each cell's boxes in ascending order.
  const int cells = columns_ * rows_;
  first_.assign(cells + 1, 0);
  const auto for_each_cell = [&](auto&& visit) {
    for (int k = 0; k < static_cast<int>(boxes_.size()); ++k) {
      if (boxes_[k].isEmpty()) continue;
      const CellRange c = CellsOf(boxes_[k]);
      for (int y = c.y0; y <= c.y1; ++y) {
        for (int x = c.x0; x <= c.x1; ++x) visit(y * columns_ + x, k);
      }
    }
  };
  for_each_cell([&](int c, int) { ++first_[c + 1]; });
  for (int c = 0; c < cells; ++c) first_[c + 1] += first_[c];
  entries_.resize(first_[cells]);
  std::vector<int> next(first_.begin(), first_.end() - 1);
  for_each_cell([&](int c, int k) { entries_[next[c]++] = k; });
}

BoxGrid::CellRange BoxGrid::CellsOf(const Eigen::AlignedBox2d& box) const {
  const Eigen::Vector2d low = box.min() - extent_.min();
  const Eigen::Vector2d high = box.max() - extent_.min();
  return {Cell(low.x(), cell_size_.x(), columns_), Cell(high.x(), cell_size_.x(), columns_),
          Cell(low.y(), cell_size_.y(), rows_), Cell(high.y(), cell_size_.y(), rows_)};
}

template <typename Keep>
void BoxGrid::Gather(const CellRange& cells, Keep&& keep, std::vector<int>& out) const {
  for (int y = cells.y0; y <= cells.y1; ++y) {
    for (int x = cells.x0; x <= cells.x1; ++x) {
      const int c = y * columns_ + x;
      for (int e = first_[c]; e < first_[c + 1]; ++e) {
        if (keep(boxes_[entries_[e]])) out.push_back(entries_[e]);
      }
    }
  }
}

void BoxGrid::AppendMeeting(const Eigen::AlignedBox2d& box, std::vector<int>& out) const {
  if (entries_.empty() || !Usable(box)) return;
  Gather(
      CellsOf(box), [&](const Eigen::AlignedBox2d& b) { return b.intersects(box); }, out);
}

void BoxGrid::AppendHolding(const Eigen::Vector2d& point, std::vector<int>& out) const {
  if (entries_.empty() || !point.allFinite()) return;
  Gather(
      CellsOf(Eigen::AlignedBox2d(point, point)),
      [&](const Eigen::AlignedBox2d& b) { return b.contains(point); }, out);
}

void SortOnce(std::vector<int>& indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
}

std::vector<int> BoxGrid::Meeting(const Eigen::AlignedBox2d& box) const {
  std::vector<int> out;
  AppendMeeting(box, out);
  SortOnce(out);
  return out;
}

std::vector<int> BoxGrid::Holding(const Eigen::Vector2d& point) const {
  std::vector<int> out;
  AppendHolding(point, out);
  SortOnce(out);
  return out;
}

}  // namespace rtcal::surface
