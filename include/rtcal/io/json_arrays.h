#pragma once

/// \file
/// Eigen vectors and matrices as JSON arrays, the way every rtcal JSON file writes them
/// (results.json, surface.json, truth.json): a vector as one array, a matrix as an array of rows.
/// Templated on the JSON type (nlohmann::json in rtcal's sources) so that this header needs no
/// JSON library: the writers that include it bring their own.

#include <Eigen/Core>

namespace rtcal::io {

/// [x, y, z, …].
template <typename Json, typename Derived>
Json JsonVector(const Eigen::MatrixBase<Derived>& v) {
  Json out = Json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) out.push_back(static_cast<double>(v(k)));
  return out;
}

/// [[row 0], [row 1], …].
template <typename Json, typename Derived>
Json JsonMatrix(const Eigen::MatrixBase<Derived>& m) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(JsonVector<Json>(m.row(r)));
  return rows;
}

}  // namespace rtcal::io
