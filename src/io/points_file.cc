#include "rtcal/io/points_file.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/option_check.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {
namespace {

// A column name split into its base ("x", "sx", "cxy") and optional unit suffix ("mm").
struct ColumnName {
  std::string base;
  std::optional<LengthUnit> unit;
};

ColumnName SplitColumnName(const std::string& name, const InputLocation& where) {
  const auto underscore = name.rfind('_');
  if (underscore == std::string::npos) return {name, std::nullopt};
  const std::string suffix = name.substr(underscore + 1);
  try {
    return {name.substr(0, underscore), ParseLengthUnit(suffix)};
  } catch (const InvalidArgumentError&) {
    throw InputError(fmt::format("column '{}' has unit suffix '{}', expected one of m, mm, um, "
                                 "ft, in",
                                 name, suffix),
                     where);
  }
}

constexpr const char* kCoordinateColumns[] = {"x", "y", "z"};
constexpr const char* kSigmaColumns[] = {"sx", "sy", "sz"};
constexpr const char* kCovarianceColumns[] = {"cxx", "cxy", "cxz", "cyy", "cyz", "czz"};

struct Layout {
  int id = -1;
  int xyz[3] = {-1, -1, -1};
  int sigma[3] = {-1, -1, -1};
  int covariance[6] = {-1, -1, -1, -1, -1, -1};
  std::vector<std::string> names;
};

// The layout's slot of a known column base ("x", "sy", "cxz"); null for any other name.
int* SlotOf(Layout& layout, const std::string& base) {
  for (int k = 0; k < 3; ++k) {
    if (base == kCoordinateColumns[k]) return &layout.xyz[k];
    if (base == kSigmaColumns[k]) return &layout.sigma[k];
  }
  for (int k = 0; k < 6; ++k) {
    if (base == kCovarianceColumns[k]) return &layout.covariance[k];
  }
  return nullptr;
}

bool HasAll(const int* columns, int count) {
  return std::all_of(columns, columns + count, [](int column) { return column >= 0; });
}

bool HasAny(const int* columns, int count) {
  return std::any_of(columns, columns + count, [](int column) { return column >= 0; });
}

// Finds every known column, checks that units agree, and returns the unit of the coordinates.
Layout ParseHeader(const std::vector<std::string>& names, const PointsFileOptions& options,
                   const std::string& path, int line, LengthUnit* unit) {
  Layout layout;
  layout.names = names;
  std::optional<LengthUnit> found_unit;
  std::string unit_column;
  auto assign = [&](int* slot, int index) {
    if (*slot >= 0) {
      throw InputError(
          fmt::format("column '{}' given twice (also column {})", names[index], *slot + 1),
          {path, line, index + 1, names[index]});
    }
    *slot = index;
  };
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    const InputLocation where{path, line, i + 1, names[i]};
    if (names[i] == "point" || names[i] == "id" || names[i] == "name") {
      assign(&layout.id, i);
      continue;
    }
    // Only known columns carry a unit suffix; others ("point_code", "std_dev") are ignored.
    int* slot = SlotOf(layout, names[i].substr(0, names[i].rfind('_')));
    if (slot == nullptr) continue;
    const ColumnName column = SplitColumnName(names[i], where);
    assign(slot, i);
    if (column.unit) {
      if (found_unit && *found_unit != *column.unit) {
        throw InputError(
            fmt::format("column '{}' is in {}, but column '{}' is in {}", names[i],
                        LengthUnitSymbol(*column.unit), unit_column, LengthUnitSymbol(*found_unit)),
            where);
      }
      found_unit = column.unit;
      unit_column = names[i];
    }
  }
  const InputLocation header{path, line, 0, ""};
  // A file without a header row has its columns named by the job.
  const char* named_by = line > 0 ? "header has" : "the named columns have";
  if (layout.id < 0) {
    throw InputError(
        fmt::format("{} no point id column, expected one named 'point', 'id' or 'name'", named_by),
        header);
  }
  for (int k = 0; k < 3; ++k) {
    if (layout.xyz[k] < 0) {
      throw InputError(fmt::format("{1} no '{0}' coordinate column, expected '{0}' or "
                                   "'{0}_<unit>' such as '{0}_mm'",
                                   kCoordinateColumns[k], named_by),
                       header);
    }
  }
  if (HasAny(layout.sigma, 3) && !HasAll(layout.sigma, 3)) {
    throw InputError(fmt::format("{} some but not all of the sigma columns sx, sy, sz", named_by),
                     header);
  }
  if (HasAny(layout.covariance, 6) && !HasAll(layout.covariance, 6)) {
    throw InputError(
        fmt::format("{} some but not all of the covariance columns cxx cxy cxz cyy cyz czz",
                    named_by),
        header);
  }
  if (HasAll(layout.sigma, 3) && HasAll(layout.covariance, 6)) {
    throw InputError(
        fmt::format("{} both sigma (sx sy sz) and covariance (cxx …) columns; give one", named_by),
        header);
  }
  if (found_unit && options.unit && *found_unit != *options.unit) {
    throw InputError(
        fmt::format("columns are in {} (column '{}'), but the unit was given as {}",
                    LengthUnitSymbol(*found_unit), unit_column, LengthUnitSymbol(*options.unit)),
        header);
  }
  if (!found_unit && !options.unit) {
    throw InputError(
        "the coordinates' unit is not stated: add a suffix to the column names "
        "(x_mm, …) or give the unit explicitly",
        header);
  }
  *unit = found_unit ? *found_unit : *options.unit;
  return layout;
}

}  // namespace

Eigen::Vector3d ToRightHandedMetres(const Eigen::Vector3d& xyz_in_file, LengthUnit unit,
                                    const PointsFileOptions& options) {
  return ToRightHanded(xyz_in_file * MetresPer(unit) * options.scale_denominator,
                       options.handedness);
}

Handedness ParseHandedness(const std::string& text, const std::string& what) {
  if (text == "right") return Handedness::kRight;
  if (text == "left") return Handedness::kLeft;
  throw InvalidArgumentError(what, "'right' or 'left'", fmt::format("'{}'", text));
}

const char* HandednessName(Handedness handedness) noexcept {
  return handedness == Handedness::kLeft ? "left" : "right";
}

PointsTable ReadPointsTable(const std::filesystem::path& path, const PointsFileOptions& options) {
  OptionCheck()(options.scale_denominator > 0.0 && std::isfinite(options.scale_denominator),
                "scale denominator", "a finite number > 0", options.scale_denominator);
  const TextTable file = ReadTextTable(path, "points file", /*allow_empty=*/true, options.columns);
  if (file.rows.empty()) {
    throw InputError("file has no points", {file.path, file.header_line, 0, ""});
  }
  const std::string& name = file.path;
  PointsTable table;
  table.path = name;
  table.options = options;
  const Layout layout = ParseHeader(file.columns, options, name, file.header_line, &table.unit);
  std::map<std::string, int> line_of_id;
  for (const TextTable::Row& row : file.rows) {
    const int line = row.line;
    PointRecord record;
    record.line = line;
    if (!file.HasValue(row, layout.id)) {
      throw InputError("row has no point id", {name, line, layout.id + 1, "point"});
    }
    record.id = file.Text(row, layout.id);
    for (int k = 0; k < 3; ++k) record.xyz[k] = file.Number(row, layout.xyz[k]);
    if (HasAll(layout.sigma, 3)) {
      Eigen::Vector3d sigma;
      for (int k = 0; k < 3; ++k) {
        sigma[k] = file.Number(row, layout.sigma[k]);
        if (sigma[k] < 0) {
          throw InputError(fmt::format("sigma must be >= 0, got {}", sigma[k]),
                           file.Where(row, layout.sigma[k]));
        }
      }
      record.covariance = sigma.cwiseAbs2().asDiagonal().toDenseMatrix();
    } else if (HasAll(layout.covariance, 6)) {
      double c[6];
      for (int k = 0; k < 6; ++k) c[k] = file.Number(row, layout.covariance[k]);
      Eigen::Matrix3d covariance;
      covariance << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
      const double smallest =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues().minCoeff();
      if (smallest < -1e-12 * covariance.norm()) {
        throw InputError(fmt::format("covariance is not positive semi-definite (smallest "
                                     "eigenvalue {:.3g})",
                                     smallest),
                         {name, line, layout.covariance[0] + 1, "cxx"});
      }
      record.covariance = covariance;
    }
    const auto [it, inserted] = line_of_id.emplace(record.id, line);
    if (!inserted) {
      throw InputError(
          fmt::format("point id '{}' appears twice (first on line {})", record.id, it->second),
          {name, line, layout.id + 1, "point"});
    }
    table.records.push_back(std::move(record));
  }
  return table;
}

MeasuredPoints ToRightHandedMetres(const PointsTable& table) {
  const double scale = MetresPer(table.unit) * table.options.scale_denominator;
  // A left-handed frame becomes right-handed by reflecting y; the covariance transforms as
  // S C Sᵀ with S = diag(1, −1, 1).
  const Eigen::Matrix3d reflect =
      ToRightHanded(Eigen::Vector3d::Ones(), table.options.handedness).asDiagonal();
  MeasuredPoints points;
  points.reserve(table.records.size());
  for (const PointRecord& record : table.records) {
    MeasuredPoint point;
    point.id = record.id;
    point.position_m = ToRightHandedMetres(record.xyz, table.unit, table.options);
    if (record.covariance) {
      point.covariance_m2 = reflect * *record.covariance * reflect.transpose() * (scale * scale);
    }
    points.push_back(std::move(point));
  }
  return points;
}

}  // namespace rtcal::io
