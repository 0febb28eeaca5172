#include "surface/iso_lines.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <unordered_map>

namespace rtcal::surface::internal {
namespace {

// Own marching squares rather than cv::findContours: findContours traces the boundary of a
// thresholded binary image, so its vertices sit on pixel corners (up to half a cell off the level)
// and it knows nothing of the values between nodes. Interpolating along each cell edge puts every
// vertex on the level of the linearly interpolated grid, which the tests can hold against an
// analytic field, and two neighbouring cells compute the same vertex for their shared edge, which
// makes chaining exact.

using EdgeKey = std::int64_t;

struct Segment {
  EdgeKey a;
  EdgeKey b;
};

class Tracer {
 public:
  Tracer(const SquareGrid& grid, double level) : grid_(grid), level_(level) {}

  double Value(int i, int j) const {
    return grid_.values[static_cast<std::size_t>(j) * grid_.n + i];
  }
  bool Above(int i, int j) const { return Value(i, j) >= level_; }

  // Horizontal edge (i, j)-(i+1, j) and vertical edge (i, j)-(i, j+1).
  EdgeKey Horizontal(int i, int j) {
    return Crossing(2 * (static_cast<EdgeKey>(j) * grid_.n + i), i, j, i + 1, j);
  }
  EdgeKey Vertical(int i, int j) {
    return Crossing(2 * (static_cast<EdgeKey>(j) * grid_.n + i) + 1, i, j, i, j + 1);
  }

  void AddSegment(EdgeKey a, EdgeKey b) {
    const int index = static_cast<int>(segments_.size());
    segments_.push_back({a, b});
    at_edge_[a].push_back(index);
    at_edge_[b].push_back(index);
  }

  void TraceCell(int i, int j) {
    const bool b00 = Above(i, j), b10 = Above(i + 1, j), b11 = Above(i + 1, j + 1),
               b01 = Above(i, j + 1);
    const int crossed = (b00 != b10) + (b10 != b11) + (b01 != b11) + (b00 != b01);
    if (crossed == 0) return;
    if (crossed == 2) {
      std::array<EdgeKey, 2> ends{};
      int k = 0;
      if (b00 != b10) ends[k++] = Horizontal(i, j);
      if (b10 != b11) ends[k++] = Vertical(i + 1, j);
      if (b01 != b11) ends[k++] = Horizontal(i, j + 1);
      if (b00 != b01) ends[k++] = Vertical(i, j);
      AddSegment(ends[0], ends[1]);
      return;
    }
    // Saddle: the mean of the corners says whether the diagonal pair that is above is connected.
    const double centre =
        0.25 * (Value(i, j) + Value(i + 1, j) + Value(i + 1, j + 1) + Value(i, j + 1));
    const EdgeKey bottom = Horizontal(i, j), right = Vertical(i + 1, j), top = Horizontal(i, j + 1),
                  left = Vertical(i, j);
    // Cutting off corners (1,0) and (0,1), or corners (0,0) and (1,1).
    const bool cut_10_and_01 = (b00 == (centre >= level_));
    if (cut_10_and_01) {
      AddSegment(bottom, right);
      AddSegment(top, left);
    } else {
      AddSegment(left, bottom);
      AddSegment(right, top);
    }
  }

  std::vector<IsoPolyline> Chain() {
    std::vector<IsoPolyline> lines;
    std::vector<bool> used(segments_.size(), false);
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      if (used[s]) continue;
      used[s] = true;
      std::deque<EdgeKey> chain{segments_[s].a, segments_[s].b};
      const bool closed = Extend(chain, used, /*forward=*/true);
      if (!closed) Extend(chain, used, /*forward=*/false);
      IsoPolyline line;
      line.closed = closed;
      for (const EdgeKey key : chain) {
        const Eigen::Vector2d& p = points_.at(key);
        if (line.vertices_m.empty() || line.vertices_m.back() != p) line.vertices_m.push_back(p);
      }
      if (closed && line.vertices_m.size() > 1 && line.vertices_m.front() == line.vertices_m.back())
        line.vertices_m.pop_back();
      if (line.vertices_m.size() >= 2) lines.push_back(std::move(line));
    }
    return lines;
  }

 private:
  EdgeKey Crossing(EdgeKey key, int ia, int ja, int ib, int jb) {
    if (points_.count(key) == 0) {
      const double va = Value(ia, ja), vb = Value(ib, jb);
      const double t = (level_ - va) / (vb - va);  // va != vb: exactly one end is above
      const Eigen::Vector2d pa(grid_.origin_m + ia * grid_.spacing_m,
                               grid_.origin_m + ja * grid_.spacing_m);
      const Eigen::Vector2d pb(grid_.origin_m + ib * grid_.spacing_m,
                               grid_.origin_m + jb * grid_.spacing_m);
      points_[key] = pa + t * (pb - pa);
    }
    return key;
  }

  // Appends (forward) or prepends segments that continue the chain; true when it closed on itself.
  bool Extend(std::deque<EdgeKey>& chain, std::vector<bool>& used, bool forward) {
    while (true) {
      const EdgeKey end = forward ? chain.back() : chain.front();
      const EdgeKey other_end = forward ? chain.front() : chain.back();
      int next = -1;
      for (const int candidate : at_edge_[end]) {
        if (!used[static_cast<std::size_t>(candidate)]) next = candidate;
      }
      if (next < 0) return false;
      used[static_cast<std::size_t>(next)] = true;
      const Segment& segment = segments_[static_cast<std::size_t>(next)];
      const EdgeKey far = segment.a == end ? segment.b : segment.a;
      if (far == other_end) return true;
      if (forward) {
        chain.push_back(far);
      } else {
        chain.push_front(far);
      }
    }
  }

  const SquareGrid& grid_;
  double level_;
  std::vector<Segment> segments_;
  std::unordered_map<EdgeKey, std::vector<int>> at_edge_;
  std::unordered_map<EdgeKey, Eigen::Vector2d> points_;
};

// The parameter interval [t0, t1] within [0, 1] of p + t (q - p) inside the disc; false if none.
bool InsideInterval(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double radius_m, double& t0,
                    double& t1) {
  const Eigen::Vector2d d = q - p;
  const double a = d.squaredNorm();
  const double c = p.squaredNorm() - radius_m * radius_m;
  if (a == 0.0) {
    t0 = 0.0;
    t1 = 1.0;
    return c <= 0.0;
  }
  const double b = 2.0 * p.dot(d);
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return false;
  const double root = std::sqrt(discriminant);
  t0 = std::max(0.0, (-b - root) / (2.0 * a));
  t1 = std::min(1.0, (-b + root) / (2.0 * a));
  // Vertices that lie on the rim up to rounding should not split a line in two.
  constexpr double kSnap = 1e-9;
  if (t0 < kSnap) t0 = 0.0;
  if (t1 > 1.0 - kSnap) t1 = 1.0;
  return t0 < t1;
}

// The parts of `line` inside the disc of radius `radius_m` around (0, 0); a closed line that
// crosses the rim becomes open pieces.
std::vector<IsoPolyline> ClipToDisc(const IsoPolyline& line, double radius_m) {
  const std::vector<Eigen::Vector2d>& v = line.vertices_m;
  const auto outside = [radius_m](const Eigen::Vector2d& p) { return p.norm() > radius_m; };
  const auto first_outside = std::find_if(v.begin(), v.end(), outside);
  if (first_outside == v.end()) return {line};  // the disc is convex: every segment is inside

  // Walk an open vertex list; a closed line is opened at a vertex outside the disc, so no piece
  // wraps round its start.
  std::vector<Eigen::Vector2d> walk;
  if (line.closed) {
    walk.assign(first_outside, v.end());
    walk.insert(walk.end(), v.begin(), first_outside + 1);
  } else {
    walk = v;
  }
  std::vector<IsoPolyline> pieces;
  IsoPolyline piece;
  const auto flush = [&pieces, &piece]() {
    if (piece.vertices_m.size() >= 2) pieces.push_back(std::move(piece));
    piece = IsoPolyline();
  };
  for (std::size_t k = 0; k + 1 < walk.size(); ++k) {
    const Eigen::Vector2d& p = walk[k];
    const Eigen::Vector2d& q = walk[k + 1];
    double t0 = 0.0, t1 = 0.0;
    if (!InsideInterval(p, q, radius_m, t0, t1)) {
      flush();
      continue;
    }
    if (piece.vertices_m.empty() || t0 > 0.0) {
      flush();
      piece.vertices_m.push_back(p + t0 * (q - p));
    }
    piece.vertices_m.push_back(p + t1 * (q - p));
    if (t1 < 1.0) flush();
  }
  flush();
  return pieces;
}

}  // namespace

std::vector<IsoPolyline> TraceIsoLines(const SquareGrid& grid, double level, double radius_m) {
  Tracer tracer(grid, level);
  for (int j = 0; j + 1 < grid.n; ++j) {
    for (int i = 0; i + 1 < grid.n; ++i) {
      // Skip cells that do not touch the disc: the point of the cell nearest to the centre.
      const double x0 = grid.origin_m + i * grid.spacing_m;
      const double y0 = grid.origin_m + j * grid.spacing_m;
      const double nx = std::clamp(0.0, x0, x0 + grid.spacing_m);
      const double ny = std::clamp(0.0, y0, y0 + grid.spacing_m);
      if (nx * nx + ny * ny > radius_m * radius_m) continue;
      tracer.TraceCell(i, j);
    }
  }
  std::vector<IsoPolyline> clipped;
  for (const IsoPolyline& line : tracer.Chain()) {
    for (IsoPolyline& piece : ClipToDisc(line, radius_m)) clipped.push_back(std::move(piece));
  }
  return clipped;
}

}  // namespace rtcal::surface::internal
