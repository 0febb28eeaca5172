#pragma once

// The `analysis` mapping that epoch files and wing scenarios share (epoch_set.h).

#include <fmt/format.h>

#include "rtcal/core/significance.h"
#include "rtcal/deflection/epoch_set.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/io/yaml_writer.h"

namespace rtcal::deflection {

/// The settings in `analysis`, those of `fallback` where a key is absent.
inline AnalysisSettings ReadAnalysisSettings(const io::Field& analysis, AnalysisSettings fallback) {
  analysis.OnlyKeys({"alpha", "data_snooping"});
  if (analysis.Has("alpha")) {
    fallback.alpha = analysis["alpha"].Number();
    if (!IsSignificanceLevel(fallback.alpha)) {
      analysis["alpha"].Fail(
          fmt::format("must be {}, got {}", SignificanceLevelDomain(), fallback.alpha));
    }
  }
  fallback.data_snooping = analysis.BoolOr("data_snooping", fallback.data_snooping);
  return fallback;
}

/// `analysis: {alpha: A, data_snooping: B}` as `ReadAnalysisSettings` reads it.
inline void WriteAnalysisSettings(const AnalysisSettings& settings, io::YamlWriter& out) {
  out.Key("analysis").BeginMap(io::YamlWriter::Style::kFlow);
  out.Key("alpha").Value(settings.alpha);
  out.Key("data_snooping").Value(settings.data_snooping);
  out.EndMap();
}

}  // namespace rtcal::deflection
