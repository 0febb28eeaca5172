#pragma once

// The evaluation of evaluation.h, given the instrument's site in the session's frame.

#include <functional>

#include <Eigen/Core>

#include "rtcal/range/evaluation.h"
#include "rtcal/range/track.h"

namespace rtcal::range {

struct InstrumentFrame {
  Eigen::Vector3d position_in_site = Eigen::Vector3d::Zero();             // polar instruments
  Eigen::Matrix3d local_from_site = Eigen::Matrix3d::Identity();          // polar instruments
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> site_from_ecef;  // ECEF tracks
};

Evaluation EvaluateInstrument(const SmoothedTrack& reference, const InstrumentTrack& instrument,
                              const InstrumentFrame& frame, const EvaluationOptions& options);

}  // namespace rtcal::range
