#pragma once

/// \file
/// The panel layout file of a reflector (YAML, schema version 1; docs/panels.md), read into a
/// `surface::PanelLayout`. Two forms, exactly one per file:
///
/// ```yaml
/// rtcal_panels: 1          # schema version (required)
/// name: 12 m dish          # free text (optional)
/// frame: dish              # required: the dish frame of the layout axes (surface/panels.h):
///                          # origin at the vertex, +z towards the focus, right-handed, x the
///                          # data frame's x projected onto the aperture plane
/// unit: mm                 # of every length below: m, mm, um, ft or in (required)
/// angle_unit: deg          # deg | rad: of every azimuth (from x towards y); needed with azimuths
/// rings:                   # form 1: rings × sectors
///   radii: [0, 2000, 4000, 6000]   # ring edges, ascending
///   sectors: [8, 16, 24]           # per ring
///   start_azimuth: 0               # of each ring's first sector (default 0)
///   adjusters: corners             # or [[radial, azimuthal], …] fractions in [0, 1] of a sector
/// panels:                  # form 2: panels one by one
///   - id: P1
///     polygon: [[0, 0], [2000, 0], [2000, 1500]]          # vertices (x, y), either sense
///     adjusters: [{id: A1, at: [100, 50]}, {id: A2, at: [1900, 50]}, {id: A3, at: [1900, 1400]}]
///   - id: P2
///     sector: {inner: 2000, outer: 4000, start: 0, end: 45}  # radii (unit), azimuths (angle_unit)
///     adjusters: [...]
/// ```
///
/// Every problem is an `InputError` naming the file, line and field: unknown keys, a wrong schema
/// version, a missing frame or unit, empty shapes, repeated ids, overlapping panels, fewer than 3
/// adjusters or adjusters on one line, and adjusters more than 1 mm outside their panel (an
/// error, not a warning: a screw outside its panel is a typo that would set the wrong panel).

#include <filesystem>
#include <string>

#include "rtcal/export.h"
#include "rtcal/surface/panels.h"

namespace rtcal::io {

/// Reads and validates the layout file at `path`.
RTCAL_EXPORT surface::PanelLayout ReadPanelLayout(const std::filesystem::path& path);

/// The same from YAML text; `source` names it in errors.
RTCAL_EXPORT surface::PanelLayout ParsePanelLayout(const std::string& yaml_text,
                                                   const std::string& source);

}  // namespace rtcal::io
