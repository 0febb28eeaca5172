// The files a project run writes for other programs (io::ProjectExports): PLY point clouds,
// V-STARS' plain point list and the COLMAP text model.

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/version.h"
#include "rtcal/io/colmap_project.h"
#include "rtcal/io/ply.h"

#include "report_internal.h"
#include "text_format.h"

namespace rtcal::report::detail {

namespace {

// x y z, their standard errors and the six distinct covariance entries (metres, m²), and whether
// there is a covariance: one vertex layout for points and projection centres.
io::PlyElement CovarianceVertices() {
  io::PlyElement vertices{"vertex", {}, {}};
  for (const char* name :
       {"x", "y", "z", "sx", "sy", "sz", "cxx", "cxy", "cxz", "cyy", "cyz", "czz"}) {
    vertices.properties.push_back({name, io::PlyType::kDouble});
  }
  vertices.properties.push_back({"has_covariance", io::PlyType::kUchar});
  return vertices;
}

std::vector<double> CovarianceVertex(const Eigen::Vector3d& position,
                                     std::optional<Eigen::Matrix3d> covariance) {
  // A covariance that is not all finite is none (the other tables leave such cells empty).
  if (covariance && !covariance->allFinite()) covariance.reset();
  std::vector<double> row(position.data(), position.data() + 3);
  const Eigen::Matrix3d c = covariance.value_or(Eigen::Matrix3d::Zero());
  for (int k = 0; k < 3; ++k) row.push_back(std::sqrt(std::max(0.0, c(k, k))));
  for (const auto& [i, j] : {std::pair{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}) {
    row.push_back(c(i, j));
  }
  row.push_back(covariance ? 1.0 : 0.0);
  return row;
}

std::vector<std::string> PlyComments(const Context& c, const std::string& what) {
  return {
      fmt::format("rtcal {} {}: {}", VersionString(), what, c.title),
      "frame: the project's site (world) frame, right-handed; lengths in metres",
      fmt::format("sx sy sz: standard errors, cxx..czz: covariance (m^2), {}",
                  c.aposteriori ? "a posteriori (a priori x sigma0^2)" : "a priori (sigma0 = 1)"),
      "has_covariance 0: the values are held or undetermined and the sigmas are 0"};
}

std::string PointsPly(const Context& c) {
  io::PlyElement vertices = CovarianceVertices();
  const double scale = c.sigma_scale * c.sigma_scale;
  for (const adjust::AdjustedPoint& p : c.Run().adjustment.points) {
    vertices.rows.push_back(CovarianceVertex(
        p.point_in_world,
        p.has_covariance ? std::optional<Eigen::Matrix3d>(p.covariance * scale) : std::nullopt));
  }
  std::vector<std::string> comments = PlyComments(c, "adjusted points");
  comments.push_back("vertex k is row k of points.csv");
  return io::PlyText(comments, {vertices});
}

std::string CamerasPly(const Context& c) {
  io::PlyElement vertices = CovarianceVertices();
  const double scale = c.sigma_scale * c.sigma_scale;
  for (const adjust::AdjustedImage& image : c.Run().adjustment.images) {
    vertices.rows.push_back(CovarianceVertex(
        image.centre_in_world(),
        image.has_covariance
            ? std::optional<Eigen::Matrix3d>(image.covariance.bottomRightCorner<3, 3>() * scale)
            : std::nullopt));
  }
  std::vector<std::string> comments = PlyComments(c, "projection centres");
  comments.push_back("vertex k is the centre of the image in row k of images.csv");
  return io::PlyText(comments, {vertices});
}

// label X Y Z σX σY σZ per line, white-space separated, no header (V-STARS' plain 3-D point
// text); the file's name states the unit. A label's white space becomes '_'.
std::string VstarsText(const Context& c) {
  const int d = DecimalsResolving(1e-7, c.metres_per_unit, 12);  // 0.1 µm
  std::string out;
  auto to = std::back_inserter(out);
  for (const adjust::AdjustedPoint& p : c.Run().adjustment.points) {
    std::string label = p.id;
    std::replace_if(
        label.begin(), label.end(),
        [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n'; }, '_');
    const Eigen::Vector3d s = p.has_covariance ? Eigen::Vector3d(p.StandardErrors() * c.sigma_scale)
                                               : Eigen::Vector3d::Zero();
    fmt::format_to(to, "{} {:.{}f} {:.{}f} {:.{}f} {:.{}f} {:.{}f} {:.{}f}\n", label,
                   c.L(p.point_in_world.x()), d, c.L(p.point_in_world.y()), d,
                   c.L(p.point_in_world.z()), d, c.L(s.x()), d, c.L(s.y()), d, c.L(s.z()), d);
  }
  return out;
}

}  // namespace

std::vector<OutputFile> ExportFiles(const Context& c) {
  const io::ProjectExports& exports = c.Project().exports;
  std::vector<OutputFile> files;
  // What cannot be written names its file.
  const auto add = [&files](const std::string& name, const auto& text) {
    try {
      files.push_back({name, text()});
    } catch (const InvalidArgumentError& e) {
      throw InvalidArgumentError(fmt::format("{}: {}", name, e.what()));
    }
  };
  if (exports.ply) {
    add("points.ply", [&] { return PointsPly(c); });
    add("cameras.ply", [&] { return CamerasPly(c); });
  }
  if (exports.vstars) {
    add(fmt::format("points-vstars-{}.txt", c.unit_symbol), [&] { return VstarsText(c); });
  }
  if (exports.colmap) {
    io::ColmapExport colmap;
    add("colmap/cameras.txt", [&] {
      colmap = io::ColmapFromAdjustment(c.Project(), c.Run().network, c.Run().adjustment);
      return io::ColmapCamerasText(colmap.model);
    });
    add("colmap/images.txt", [&] { return io::ColmapImagesText(colmap.model); });
    add("colmap/points3D.txt", [&] { return io::ColmapPoints3DText(colmap.model); });
  }
  return files;
}

}  // namespace rtcal::report::detail
