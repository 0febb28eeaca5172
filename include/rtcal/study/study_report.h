#pragma once

/// \file
/// The accuracy studies' tables and plots (accuracy_studies.h) as files: a Markdown page per
/// study with its tables (lengths in mm, angles in arc seconds, every Monte Carlo figure with its
/// standard error), a CSV of the same numbers (SI units, one row per configuration), and for the
/// modern network an SVG plot of relative precision against images, targets and noise. Built
/// with report's document and chart toolkit; written by report (`WriteStudyFiles`).
///
///     study::WriteStudyFiles(study::PaperStudyFiles(paper), "docs/studies");

#include <filesystem>
#include <vector>

#include "rtcal/export.h"
#include "rtcal/report/document.h"
#include "rtcal/study/accuracy_studies.h"

namespace rtcal::study {

/// One file: its name inside the output directory and its content.
using StudyFile = report::OutputFile;

/// paper-1959.md, paper-1959.csv.
RTCAL_EXPORT std::vector<StudyFile> PaperStudyFiles(const PaperStudy& study);
/// axes-from-shape.md, axes-from-shape.csv.
RTCAL_EXPORT std::vector<StudyFile> AxesStudyFiles(const AxesStudy& study);
/// modern-network.md, modern-network.csv, modern-network-scaling.svg.
RTCAL_EXPORT std::vector<StudyFile> ModernStudyFiles(const ModernStudy& study);

/// honest-precision.md: every configuration's empirical / predicted ratio from the three studies
/// in one table (requirement: 1 within its Monte Carlo uncertainty).
RTCAL_EXPORT StudyFile HonestPrecisionFile(const PaperStudy& paper, const AxesStudy& axes,
                                           const ModernStudy& modern);

/// Writes each file atomically into `directory` (created when missing; report::WriteFiles);
/// files of other names there are left alone. Throws `InputError` when a file cannot be written.
RTCAL_EXPORT void WriteStudyFiles(const std::vector<StudyFile>& files,
                                  const std::filesystem::path& directory);

}  // namespace rtcal::study
