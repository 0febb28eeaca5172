#pragma once

// The 1959 tables as the tests read them from ../shared/data (never copied into a test).

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rtcal/core/measured_point.h"
#include "rtcal/io/points_file.h"

namespace rtcal::testing {

inline std::filesystem::path OckertDir() {
  return std::filesystem::path(RTCAL_SHARED_DATA_DIR) / "ockert1959";
}

// Table II as printed: model mm in the left-handed A-7 machine frame.
inline io::PointsTable OckertTable2Raw() {
  return io::ReadPointsTable(OckertDir() / "table2_model_coordinates.tsv", {});
}

inline std::vector<Eigen::Vector3d> OckertTable2ModelMm() {
  std::vector<Eigen::Vector3d> xyz;
  for (const auto& record : OckertTable2Raw().records) xyz.push_back(record.xyz);
  return xyz;
}

// Table II at full scale, metres, right-handed (y reflected).
inline MeasuredPoints OckertTable2FullScale() {
  io::PointsFileOptions options;
  options.scale_denominator = 60;
  options.handedness = io::Handedness::kLeft;
  return io::ToRightHandedMetres(
      io::ReadPointsTable(OckertDir() / "table2_model_coordinates.tsv", options));
}

// Table IV: z errors of the levelled model at full scale, mm, by point id.
inline std::map<std::string, double> OckertTable4Mm() {
  std::map<std::string, double> errors;
  std::ifstream in(OckertDir() / "table4_z_errors.tsv");
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream fields(line);
    std::string id;
    double dz = 0;
    fields >> id >> dz;
    errors[id] = dz;
  }
  return errors;
}

}  // namespace rtcal::testing
