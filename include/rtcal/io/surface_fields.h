#pragma once

/// \file
/// The surface-analysis fields shared by a surface job (surface_job.h), a project's `surface`
/// section (project.h) and a scenario's (sim/scenario.h): design, construction_axes, best_fit,
/// general_quadric, snooping_alpha, snooping_level, taper, focal_zones, ruze_frequencies, error_map,
/// panels (a layout file relative to the file read: io/panel_layout.h). Part of the
/// project formats, not of io's file toolkit: it needs the surface module's options.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rtcal/core/significance.h"
#include "rtcal/export.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/surface/surface_analysis.h"

namespace rtcal::io {

/// `keys` and the keys `ReadSurfaceAnalysisFields` reads, for a caller's `OnlyKeys`.
RTCAL_EXPORT std::vector<std::string> WithSurfaceAnalysisKeys(std::vector<std::string> keys);

struct SurfaceAnalysisFields {
  surface::SurfaceAnalysisOptions analysis;
  /// A given construction-axes vertex as written (the caller knows its unit and frame).
  std::optional<Eigen::Vector3d> given_vertex;
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;
};

/// Reads those keys of `section` (a mapping; unknown keys are the caller's check). The design
/// focal length is read from `design` unless `design_focal_length_m` gives it (a scenario's
/// reflector states it).
RTCAL_EXPORT SurfaceAnalysisFields ReadSurfaceAnalysisFields(
    const Field& section, std::optional<double> design_focal_length_m = std::nullopt);

/// A snooping level, `test` or `family` (adjustment and surface sections alike).
RTCAL_EXPORT SnoopingLevel ReadSnoopingLevel(const Field& level);

/// A published focal length to report beside the fit: `reference: {focal_length: LENGTH,
/// sigma: LENGTH, source: TEXT}` (sigma optional), read by `ReadSurfaceAnalysisFields` into
/// `SurfaceAnalysisOptions::published_focal_length`.
RTCAL_EXPORT surface::PublishedFocalLength ReadReferenceFocalLength(const Field& reference);

}  // namespace rtcal::io
