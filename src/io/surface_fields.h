#pragma once

// The surface-analysis fields shared by a surface job (surface_job.h) and a project's `surface`
// section (project.h): design, construction_axes, best_fit, general_quadric, snooping_alpha,
// taper, focal_zones, ruze_frequencies, error_map.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rtcal/surface/surface_analysis.h"

#include "io/yaml_field.h"

namespace rtcal::io {

// The keys `ReadSurfaceAnalysisFields` reads, for the callers' `OnlyKeys` lists.
#define RTCAL_SURFACE_ANALYSIS_KEYS                                                        \
  "design", "construction_axes", "best_fit", "general_quadric", "snooping_alpha", "taper", \
      "focal_zones", "ruze_frequencies", "error_map"

struct SurfaceAnalysisFields {
  surface::SurfaceAnalysisOptions analysis;
  /// A given construction-axes vertex as written (the caller knows its unit and frame).
  std::optional<Eigen::Vector3d> given_vertex;
  double error_map_interval_m = 0.010;
  bool error_map_on_construction_axes = true;
};

// Reads those keys of `section` (a mapping; unknown keys are the caller's check).
SurfaceAnalysisFields ReadSurfaceAnalysisFields(const Field& section);

// A published focal length to report beside the fit: `reference: {focal_length: LENGTH,
// source: TEXT}` (projects and scenarios).
struct ReferenceFocalLength {
  double focal_length_m = 0.0;
  std::string source;
};
ReferenceFocalLength ReadReferenceFocalLength(const Field& reference);

}  // namespace rtcal::io
