#pragma once

/// \file
/// Error maps: the deviations of a surface from its design, interpolated over the aperture with
/// their iso-error lines, for a contour map like Fig. 5 of Ockert (1959) for the Ohio State 40-ft
/// reflector (iso-error lines every 10 mm, point numbers, rim outline). Surface computes the
/// values; the pictures and files are report's (rtcal/report/error_map_figure.h).
///
/// Frame and units. The points are given in the aperture plane of the reflector, in metres: `x_m`
/// and `y_m` are coordinates in a plane perpendicular to the reference axis with the axis at
/// (0, 0), and `deviation_m` is the deviation at that point (axial, normal or half path length —
/// whatever the caller computed; the map does not care). Every number in `ErrorMap` is in metres;
/// only the pictures and the CSV use `ErrorMapOptions::display_unit`.
///
/// How the map is made
/// 1. The scattered deviations of the points that are not flagged are interpolated over the
///    aperture by a thin-plate spline (Duchon 1976; Wahba 1990, ch. 2), with a small smoothing term
///    so that noisy or duplicated points do not make it oscillate. More than 2000 points are first
///    averaged into at most 44 × 44 square bins, which keeps the dense solve small.
/// 2. The spline is sampled on a square grid of `grid_size` × `grid_size` nodes over
///    [-R, R] × [-R, R], R the aperture radius.
/// 3. Iso-error lines are traced on that grid at every multiple of `iso_interval_m` between the
///    smallest and largest deviation inside the aperture (marching squares with linear
///    interpolation along the cell edges), and clipped to the rim circle.
///
///     rtcal::surface::ErrorMapOptions options;
///     options.title = "Ohio State 40-ft reflector: axial error";
///     const rtcal::surface::ErrorMap map = rtcal::surface::ComputeErrorMap(points, options);
///     const std::string svg = rtcal::report::ErrorMapSvg(map);
///
/// Errors. Nothing here prints or aborts. Bad options and non-finite values throw
/// `rtcal::InvalidArgumentError`; fewer than 3 usable points or points that all lie on one line
/// throw `rtcal::GeometryError`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/measured_point.h"
#include "rtcal/core/units.h"
#include "rtcal/export.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::surface {

/// One measured point of the map.
struct ErrorMapPoint {
  std::string id;            ///< Point name as printed beside its dot ("17").
  double x_m = 0.0;          ///< Aperture-plane x, metres, reference axis at 0.
  double y_m = 0.0;          ///< Aperture-plane y, metres, reference axis at 0.
  double deviation_m = 0.0;  ///< Deviation from the design surface, metres (positive: red).
  /// A blunder: drawn as a red cross and left out of the interpolation.
  bool flagged = false;
};

/// The most iso-error lines a map draws.
constexpr int kMaxIsoLines = 200;

/// How the map is computed and drawn.
struct ErrorMapOptions {
  /// Spacing of the iso-error lines, metres, > 0 (Fig. 5 of the paper: 10 mm).
  double iso_interval_m = 0.010;
  /// When the interval would draw more than `kMaxIsoLines` lines over the deviations: false
  /// refuses it (`InvalidArgumentError`), true draws the smallest interval of 1, 2 or 5 × 10ⁿ m
  /// that stays within them and keeps the one asked for in `ErrorMap::requested_iso_interval_m`
  /// (what a report over measured data wants: the range is known only after the adjustment).
  bool coarsen_iso_interval = false;
  /// Rim radius around (0, 0), metres, >= 0; 0 takes the largest radius among the points.
  double aperture_radius_m = 0.0;
  /// Unit of every number in the pictures (labels, legend, axes) and in the CSV.
  LengthUnit display_unit = LengthUnit::kMillimetres;
  /// Title printed above the map, e.g. "Ohio State 40-ft reflector: axial error"; may be empty.
  /// The PNG draws text with OpenCV's Hershey font, which has ASCII characters only.
  std::string title;
  /// Width = height of the PNG and of the SVG canvas, pixels, in [200, 8000].
  int image_size_px = 1000;
  /// Nodes per side of the interpolation grid over the aperture's bounding square, in [11, 2001].
  int grid_size = 201;
  /// Smoothing weight of the thin-plate spline, >= 0, dimensionless (added to the kernel's
  /// diagonal with coordinates scaled by the aperture radius). 0 interpolates the points exactly;
  /// 1e-4 (the default) leaves exact data within a few micrometres of exact interpolation and keeps
  /// the solve well conditioned; around 1e-2 visibly smooths noise of the order of the interval.
  double smoothing = 1e-4;
};

/// One iso-error line: a polyline in the aperture plane, metres, clipped to the rim.
struct IsoPolyline {
  /// (x, y) vertices in metres, same frame as `ErrorMapPoint`. A closed line does not repeat its
  /// first vertex at the end.
  std::vector<Eigen::Vector2d> vertices_m;
  bool closed = false;  ///< True when the last vertex joins the first (a loop inside the rim).
};

/// Every iso-error line of one level.
struct IsoLevel {
  double level_m = 0.0;                ///< A multiple of `iso_interval_m`, metres.
  std::vector<IsoPolyline> polylines;  ///< May be empty when the level only touches the grid.
};

/// The computed map. Plain data: copy it, inspect it, draw it.
///
/// The grid holds finite numbers everywhere. Nodes outside the aperture carry the spline's
/// extrapolation (used only to trace iso-lines up to the rim) and are marked by `grid_inside` = 0;
/// the pictures never show them.
struct ErrorMap {
  /// The options used, with `aperture_radius_m` resolved (never 0).
  ErrorMapOptions options;
  /// The points as given (flagged ones included).
  std::vector<ErrorMapPoint> points;
  /// Points that entered the spline (not flagged) and spline nodes after binning (equal when no
  /// binning was needed).
  int fitted_point_count = 0;
  int spline_node_count = 0;
  /// RMS of (point deviation − spline value) over the fitted points, metres: the smoothing's cost.
  double spline_rms_residual_m = 0.0;

  /// Node spacing of the grid, metres: 2 R / (grid_size − 1).
  double grid_spacing_m = 0.0;
  /// Interpolated deviations, metres, row-major: `grid_deviation_m[j * grid_size + i]` belongs to
  /// the node (NodeX(i), NodeY(j)).
  std::vector<double> grid_deviation_m;
  /// 1 where the node lies inside the aperture (x² + y² <= R²), else 0; same layout.
  std::vector<std::uint8_t> grid_inside;
  /// Smallest and largest grid deviation inside the aperture, metres.
  double min_deviation_m = 0.0;
  double max_deviation_m = 0.0;

  /// Every multiple of `options.iso_interval_m` in [min_deviation_m, max_deviation_m], ascending.
  std::vector<IsoLevel> levels;
  /// The interval asked for, when `coarsen_iso_interval` replaced it (`options` holds the one
  /// drawn); empty otherwise.
  std::optional<double> requested_iso_interval_m;

  /// x of grid column i, metres: −R + i · grid_spacing_m.
  double NodeX(int i) const { return -options.aperture_radius_m + i * grid_spacing_m; }
  /// y of grid row j, metres: −R + j · grid_spacing_m.
  double NodeY(int j) const { return -options.aperture_radius_m + j * grid_spacing_m; }
  /// The grid deviation at node (i, j), metres.
  double NodeDeviation(int i, int j) const {
    return grid_deviation_m[static_cast<std::size_t>(j) * options.grid_size + i];
  }
};

/// Interpolates the deviations of `points` over the aperture and traces the iso-error lines.
///
/// Throws `InvalidArgumentError` for an option outside its documented range, for a non-finite
/// coordinate or deviation (the message names the point), or when `iso_interval_m` is so small
/// that more than 200 levels would be drawn; `GeometryError` when fewer than 3 points are not
/// flagged, when those points all lie on one line (or at one place), or when the aperture radius
/// resolves to 0; `SolveError` when the spline system is singular (with `smoothing` = 0 and two
/// points at one position).
RTCAL_EXPORT ErrorMap ComputeErrorMap(const std::vector<ErrorMapPoint>& points,
                                      const ErrorMapOptions& options);

/// The error map of a surface analysis' axial deviations from the design, over the aperture
/// plane of the chosen axes (construction axes when asked for and present, else the best-fit
/// axes); the points the paraboloid fit's data snooping set aside are flagged.
struct SurfaceErrorMap {
  std::vector<ErrorMapPoint> points;
  ErrorMap map;
  bool construction_axes = false;  ///< Which axes the map is drawn on.
};

/// The map of `analysis` over `points` (the analysed points, parallel to its per-point
/// results), iso-lines every `interval_m` (coarsened when it would draw too many), titled
/// "<name>: axial deviation from design (… axes), + towards focus".
/// Throws what `ComputeErrorMap` throws, and `InvalidArgumentError` when `points` and the
/// analysis differ in length.
RTCAL_EXPORT SurfaceErrorMap ComputeSurfaceErrorMap(const std::string& name,
                                                    const MeasuredPoints& points,
                                                    const SurfaceAnalysis& analysis,
                                                    double interval_m, bool on_construction_axes,
                                                    LengthUnit display_unit);

/// The map of the refocused surface: the normal deviations from the best-fit paraboloid
/// (`SurfaceAnalysis::refocused`, positive towards the focus) over its own aperture plane, the
/// best fit's blunders flagged; `construction_axes` is false. Throws as `ComputeSurfaceErrorMap`.
RTCAL_EXPORT SurfaceErrorMap ComputeRefocusedErrorMap(const std::string& name,
                                                      const MeasuredPoints& points,
                                                      const SurfaceAnalysis& analysis,
                                                      double interval_m, LengthUnit display_unit);

}  // namespace rtcal::surface
