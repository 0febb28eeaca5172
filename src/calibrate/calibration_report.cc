// The calibration's report, residual figure and output files.

#include <cmath>
#include <map>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/calibrate/board_calibration.h"
#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/io/camera_formats.h"
#include "rtcal/io/rig_file.h"
#include "rtcal/report/plot.h"
#include "rtcal/report/svg.h"

namespace rtcal::calibrate {
namespace {

using Model = camera::CollinearityModel;
using report::Align;

// A parameter in the camera file's units (mm): its scale from SI and the unit's name.
std::pair<double, const char*> FileUnit(Model::Parameter p) {
  return {Model::MillimetreScale(p), Model::MillimetreUnit(p)};
}

// The camera as OpenCV's intrinsics (the OpenCV file's numbers).
void AddOpenCvTable(report::Section& section, const Model& model,
                    const camera::DigitalSensor& sensor) {
  const camera::OpenCvIntrinsics cv = camera::OpenCvIntrinsicsFrom(model, sensor);
  std::vector<std::string> row{fmt::format("{:.3f}", cv.fx_px), fmt::format("{:.3f}", cv.fy_px),
                               fmt::format("{:.3f}", cv.cx_px), fmt::format("{:.3f}", cv.cy_px)};
  for (double k : cv.dist_coeffs) row.push_back(fmt::format("{:.5g}", k));
  section.Add(report::Table("The same as OpenCV's intrinsics (pixels; k unitless)",
                            {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}, {}, {row}));
}

void CameraSection(report::Document& doc, const CameraResult& camera) {
  const adjust::AdjustedCamera& adjusted = camera.adjustment.cameras.at(0);
  const adjust::Statistics& s = camera.adjustment.statistics;
  report::Section& section = doc.Add("Camera " + camera.id);
  section.Paragraph(fmt::format(
      "{} of {} photographs used, {} image points; a-priori σ of a corner {:.4f} px (estimated "
      "from these photographs: the option's sigma times the first adjustment's σ0 as its inliers "
      "give it, so the χ² test says how well the observations kept after snooping agree with "
      "their core, not whether an independent sigma holds); σ0 **{:.3f}** on {} degrees of "
      "freedom (χ² {:.1f}, accepted between {:.1f} and {:.1f}: {}); RMS residual {:.4f} px "
      "(√(Σ|v|²/points)).",
      camera.adjustment.images.size(), camera.images.size(), camera.network.image_points.size(),
      camera.sigma_px, s.sigma0, s.redundancy, s.chi_square, s.chi_square_lower, s.chi_square_upper,
      s.chi_square_passed ? "passed" : "rejected", camera.rms_px));
  const Eigen::VectorXd sigma = camera.StandardErrors();
  report::Table parameters("Interior orientation (σ a posteriori)",
                           {"parameter", "value", "σ", "unit"},
                           {Align::kLeft, Align::kRight, Align::kRight, Align::kLeft});
  for (std::size_t i = 0; i < adjusted.free_parameters.size(); ++i) {
    const Model::Parameter p = adjusted.free_parameters[i];
    const auto [scale, unit] = FileUnit(p);
    parameters.rows.push_back({Model::ParameterName(p),
                               fmt::format("{:.6g}", adjusted.model.parameters()[p] * scale),
                               fmt::format("{:.3g}", sigma[static_cast<int>(i)] * scale), unit});
  }
  section.Add(parameters);
  if (adjusted.model.parameters()[Model::kB2] != 0.0) {
    section.Note(
        "The shear B2 has no counterpart in OpenCV's model: no OpenCV file is written "
        "for this camera.");
  } else {
    AddOpenCvTable(section, adjusted.model, *camera.calibration.sensor);
  }
  const Eigen::MatrixXd correlation = adjusted.Correlation();
  report::Table high("Correlations above 0.9", {"parameters", "correlation"},
                     {Align::kLeft, Align::kRight});
  for (int a = 0; a < correlation.rows(); ++a) {
    for (int b = a + 1; b < correlation.cols(); ++b) {
      if (std::abs(correlation(a, b)) > 0.9) {
        high.rows.push_back(
            {fmt::format("{} – {}", Model::ParameterName(adjusted.free_parameters[a]),
                         Model::ParameterName(adjusted.free_parameters[b])),
             fmt::format("{:+.3f}", correlation(a, b))});
      }
    }
  }
  if (high.rows.empty()) {
    section.Paragraph("No two parameters correlate above 0.9.");
  } else {
    section.Add(high);
  }
  report::Table images("Photographs", {"image", "corners found", "used", "RMS (px)"},
                       {Align::kLeft, Align::kRight, Align::kRight, Align::kRight});
  for (const ImageSummary& i : camera.images) {
    images.rows.push_back({i.id, i.found ? std::to_string(i.corners) : "board not found",
                           std::to_string(i.used),
                           i.used > 0 ? fmt::format("{:.4f}", i.rms_px) : "–"});
  }
  section.Add(images);
  if (camera.adjustment.removed.empty()) {
    section.Paragraph(
        fmt::format("Data snooping removed no observation (critical |w| {:.2f}).", s.w_critical));
  } else {
    report::Table removed(
        fmt::format("Removed by data snooping (critical |w| {:.2f})", s.w_critical),
        {"observation", "|w|"}, {Align::kLeft, Align::kRight});
    for (const adjust::RemovedObservation& r : camera.adjustment.removed) {
      removed.rows.push_back({r.description, fmt::format("{:.2f}", std::abs(r.standardised))});
    }
    section.Add(removed);
  }
}

}  // namespace

std::string CalibrationResidualSvg(const BoardCalibration& calibration) {
  report::Chart chart;
  chart.title = "Calibration residuals";
  chart.subtitle =
      "radial and tangential residual against the distance from the principal "
      "point; histogram of the w-test statistics";
  chart.columns = 2;
  for (const CameraResult& camera : calibration.cameras) {
    const camera::DigitalSensor& sensor = *camera.calibration.sensor;
    const Model& model = camera.adjustment.cameras.at(0).model;
    report::Series radial, tangential;
    radial.kind = tangential.kind = report::Series::Kind::kPoints;
    radial.label = "radial";
    tangential.label = "tangential";
    radial.colour = report::SeriesColour(0);
    tangential.colour = report::SeriesColour(1);
    radial.marker_radius = tangential.marker_radius = 1.5;
    std::vector<double> w;
    const auto& residuals = camera.adjustment.residuals;
    for (std::size_t i = 0; i + 1 < residuals.size(); ++i) {
      const adjust::Residual& rx = residuals[i];
      const adjust::Residual& ry = residuals[i + 1];
      if (rx.kind != adjust::ObservationKind::kImagePoint || rx.component != 0 ||
          ry.index != rx.index) {
        continue;
      }
      w.push_back(rx.standardised);
      w.push_back(ry.standardised);
      const Eigen::Vector2d offset =
          camera.network.image_points[rx.index].point_in_image_m - model.principal_point_m();
      const double r = offset.norm();
      if (r == 0) continue;
      const Eigen::Vector2d v(rx.residual / sensor.pitch_x_m(), ry.residual / sensor.pitch_y_m());
      const Eigen::Vector2d u = offset / r;
      radial.x.push_back(r / sensor.mean_pitch_m());
      radial.y.push_back(v.dot(u));
      tangential.x.push_back(r / sensor.mean_pitch_m());
      tangential.y.push_back(u.x() * v.y() - u.y() * v.x());
    }
    report::Plot scatter;
    scatter.title = "camera " + camera.id;
    scatter.x.label = "distance from the principal point (px)";
    scatter.y.label = "residual (px)";
    scatter.series = {radial, tangential};
    scatter.y_references.push_back({0.0, "", "#888888", ""});
    chart.panels.push_back(scatter);

    report::Plot histogram;
    histogram.title = "camera " + camera.id + ": w";
    histogram.x.label = "w (standardised residual)";
    histogram.y.label = "observations";
    histogram.legend = false;
    const double bin = 0.5;
    std::map<int, int> counts;
    for (double value : w) ++counts[static_cast<int>(std::floor(value / bin))];
    report::Series bars;
    bars.kind = report::Series::Kind::kBars;
    bars.bar_width = bin;
    bars.colour = report::SeriesColour(0);
    for (const auto& [k, n] : counts) {
      bars.x.push_back((k + 0.5) * bin);
      bars.y.push_back(n);
    }
    histogram.series = {bars};
    const double critical = camera.adjustment.statistics.w_critical;
    histogram.x_references = {{-critical, "", "#d62728", "5 3"},
                              {critical, fmt::format("±{:.2f}", critical), "#d62728", "5 3"}};
    chart.panels.push_back(histogram);
  }
  return report::ChartSvg(chart);
}

report::Document CalibrationReport(const BoardCalibration& calibration) {
  const targets::CalibrationBoard& board = calibration.board;
  report::Document doc{"Camera calibration: board " + board.name, {}};
  report::Section& summary = doc.Add("Board and model");
  summary.Paragraph(fmt::format(
      "Board `{}` ({}): {} × {} inner corners, square {}. Object space: the board frame "
      "(right-handed, origin at the first inner corner, x along the columns, y along the rows), "
      "lengths in {}.",
      board.source.empty() ? board.name : board.source, targets::BoardTypeName(board.type),
      board.columns, board.rows,
      board.in_squares ? std::string("1 (unknown size: lengths in squares)")
                       : fmt::format("{:g} mm", board.square_m * 1e3),
      board.in_squares ? "board squares" : "metres"));
  summary.Paragraph(fmt::format(
      "Model **{}**, rtcal's self-calibrating bundle adjustment with the board's corners held "
      "fixed; nominal pixel pitch {:g} µm (it scales the values in mm, not those in pixels); "
      "data snooping {} (α {:g} per test).",
      CalibrationModelName(calibration.options.model), calibration.options.pixel_pitch_m * 1e6,
      calibration.options.data_snooping ? "on" : "off", calibration.options.snooping_alpha));
  for (const std::string& w : calibration.warnings) summary.Warning(w);
  for (const CameraResult& camera : calibration.cameras) CameraSection(doc, camera);
  if (calibration.rig) {
    const RigResult& rig = *calibration.rig;
    report::Section& section = doc.Add("Rig");
    section.Paragraph(fmt::format(
        "Joint adjustment of every camera with one relative pose per camera for all {} "
        "exposures (reference camera **{}**): {} observations, {} unknowns, σ0 **{:.3f}**, RMS "
        "{:.4f} px. `cam_from_ref` maps the reference camera's frame into the camera's; σ a "
        "posteriori, the rotation's as small angles about the camera's axes.",
        rig.exposures, rig.reference_id, rig.observations, rig.unknowns, rig.sigma0, rig.rms_px));
    const char* unit = board.LengthUnitName();
    report::Table table("Relative orientation",
                        {"camera", "exposures", "baseline", "t x", "t y", "t z", "angle (°)",
                         "σ rotation x y z (°)"},
                        {Align::kLeft, Align::kRight, Align::kRight, Align::kRight, Align::kRight,
                         Align::kRight, Align::kRight, Align::kRight});
    for (const RigCameraResult& c : rig.cameras) {
      const Eigen::Vector3d t = c.cam_from_ref.translation;
      const Eigen::VectorXd sigma = c.covariance.diagonal().cwiseSqrt();
      const auto with = [&](int i) {
        return fmt::format("{:.4f} ± {:.4f} {}", t[i], sigma[3 + i], unit);
      };
      table.rows.push_back(
          {c.id, std::to_string(c.exposures),
           fmt::format("{:.4f} {}", c.cam_from_ref.OriginOfBInA().norm(), unit), with(0), with(1),
           with(2),
           fmt::format("{:.4f}", Eigen::AngleAxisd(c.cam_from_ref.rotation).angle() * 180 / M_PI),
           fmt::format("{:.4f} {:.4f} {:.4f}", sigma[0] * 180 / M_PI, sigma[1] * 180 / M_PI,
                       sigma[2] * 180 / M_PI)});
    }
    section.Add(table);
  }
  report::Section& figures = doc.Add("Residuals");
  figures.Add(report::Figure{"residuals.svg", "calibration residuals",
                             "Residuals of the observations used, per camera.",
                             CalibrationResidualSvg(calibration)});
  return doc;
}

std::vector<std::filesystem::path> WriteCalibrationFiles(const BoardCalibration& calibration,
                                                         const std::filesystem::path& directory) {
  std::vector<report::OutputFile> files;
  for (const CameraResult& camera : calibration.cameras) {
    files.push_back({camera.id + ".yaml", camera::CameraCalibrationYaml(camera.calibration)});
    if (camera.calibration.model.parameters()[Model::kB2] == 0.0) {  // else OpenCV lacks it
      files.push_back(
          {camera.id + "-opencv.yaml",
           io::OpenCvCalibrationText(camera.calibration, io::OpenCvStorageFormat::kYaml)});
    }
  }
  if (calibration.rig) {
    // The relative poses were estimated together with the joint adjustment's interior
    // orientations, not the single calibrations': the rig's cameras are those, in files of
    // their own (<id>-rig.yaml), so that a project taking a rig camera gets the pair as solved.
    io::Rig rig;
    rig.name = calibration.board.name;
    rig.reference = calibration.rig->reference_id;
    rig.in_squares = calibration.board.in_squares;
    for (std::size_t i = 0; i < calibration.cameras.size(); ++i) {
      camera::CameraCalibration joint = calibration.cameras[i].calibration;
      joint.model = calibration.rig->models.at(i);
      joint.description += "; interior orientation of the rig's joint adjustment";
      const std::string file = joint.name + "-rig.yaml";
      files.push_back({file, camera::CameraCalibrationYaml(joint)});
      if (calibration.cameras[i].id == rig.reference) {
        rig.cameras.insert(rig.cameras.begin(), {rig.reference, file, Rigid3d{}, {}});
      }
      for (const RigCameraResult& c : calibration.rig->cameras) {
        if (c.id == calibration.cameras[i].id)
          rig.cameras.push_back({c.id, file, c.cam_from_ref, c.covariance});
      }
    }
    files.push_back({"rig.yaml", io::RigFileYaml(rig)});
  }
  const report::Document doc = CalibrationReport(calibration);
  files.push_back({"report.md", doc.Markdown()});
  files.push_back({"report.html", doc.Html()});
  // The report's figure is the residual plot: its SVG, drawn once.
  for (const report::Section& section : doc.sections) {
    for (const report::Block& block : section.blocks) {
      if (block.kind == report::Block::Kind::kFigure && block.figure.file == "residuals.svg")
        files.push_back({"residuals.svg", block.figure.svg});
    }
  }
  return report::WriteFiles(directory, files);
}

}  // namespace rtcal::calibrate
