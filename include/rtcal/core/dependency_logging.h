#pragma once

/// \file
/// Keeping the libraries rtcal calls from printing.
///
/// Ceres reports through glog, and glog, unless the program initialised it, writes every warning
/// and error to stderr: "Terminating: Number of consecutive invalid steps …" for a refinement
/// that rtcal then reports as a `SolveError`, "Jacobian matrix is rank deficient" before a
/// `GeometryError` that says the same, residual-block dumps with parameter-block addresses. The
/// library never prints, so every module that calls Ceres calls `QuietDependencyLogging()` first.
///
/// A host program that uses glog itself calls `google::InitGoogleLogging` before it calls rtcal;
/// then its own flags decide and nothing is changed. Otherwise glog's minimum level is raised to
/// FATAL once (a fatal message is a broken invariant in Ceres and still ends the process).

#include "rtcal/export.h"

namespace rtcal {

/// Raises glog's `minloglevel` to FATAL, once, unless glog has been initialised by the program.
/// Thread-safe; cheap after the first call.
RTCAL_EXPORT void QuietDependencyLogging() noexcept;

}  // namespace rtcal
