#pragma once

// The bundle adjustment of a project whose photographs were measured: its images as measured
// points (no photographs left to detect), data snooping family-wise (Šidák), no covariance (the
// tests compare positions only).

#include "rtcal/pipeline/run_project.h"

namespace rtcal::measure::testing {

inline pipeline::ProjectRun AdjustMeasured(io::Project measured) {
  for (auto& image : measured.images) image.image_path.clear();
  measured.adjustment.data_snooping.enabled = true;
  measured.adjustment.data_snooping.level = adjust::SnoopingLevel::kFamily;
  measured.adjustment.data_snooping.max_per_round = 20;
  measured.adjustment.compute_covariance = false;
  return pipeline::RunProject(measured);
}

}  // namespace rtcal::measure::testing
