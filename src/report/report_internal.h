#pragma once

// Private pieces of the project report, shared by its source files.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/units.h"
#include "rtcal/pipeline/run_project.h"
#include "rtcal/report/document.h"
#include "rtcal/report/project_report.h"

namespace rtcal::report::detail {

/// What every writer needs, built once per report: the project the stages ran on, the run and
/// the resolved options.
struct Context {
  const io::Project* project = nullptr;
  const pipeline::ProjectRun* run = nullptr;
  LengthUnit unit = LengthUnit::kMillimetres;
  double metres_per_unit = 1e-3;
  std::string unit_symbol = "mm";
  /// Factor on every standard error: 1 (a priori) or σ0 (a posteriori).
  double sigma_scale = 1.0;
  bool aposteriori = false;
  std::string title;
  /// Point id → "control", "check" (target otherwise).
  std::map<std::string, std::string> roles;

  const io::Project& Project() const { return *project; }
  const pipeline::ProjectRun& Run() const { return *run; }
  /// Length in the output unit.
  double L(double metres) const { return metres / metres_per_unit; }
  std::string Role(const std::string& point_id) const;
};

Context MakeContext(const io::Project& project, const pipeline::ProjectRun& run,
                    const ReportOptions& options);

/// One image point's residual vector (x and y components joined), image frame, metres.
struct ImagePointResidual {
  std::string image_id;
  std::string point_id;
  Eigen::Vector2d point_in_image_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d residual_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d standardised = Eigen::Vector2d::Zero();
};

/// The image-point residuals of the run, in the order of the network's image points. Throws
/// `InvalidArgumentError` for a residual whose index is outside the network.
std::vector<ImagePointResidual> ImagePointResiduals(const pipeline::ProjectRun& run);

/// Width and height of image `image_id`'s format, metres, from its project camera; empty when
/// the project does not say.
std::optional<Eigen::Vector2d> FormatSize(const Context& context, const std::string& image_id);

/// "1:12 345".
std::string RelativePrecisionText(double n);

/// results.json and points.csv (rtcal/report/project_report.h).
std::string ResultsJson(const Context& context);
std::string PointsCsvText(const Context& context);
/// The residual plot (standalone SVG document).
std::string ResidualPlotSvg(const Context& context);

/// The document of report.md and report.html; `error_map_svg` and `residuals_svg` are inlined
/// into the HTML (the error map's section only `with_surface`); the Markdown links the files.
Document ProjectDocument(const Context& context, bool with_surface,
                         const std::string& error_map_svg, const std::string& residuals_svg);

}  // namespace rtcal::report::detail
