#include "rtcal/targets/target_field.h"

#include <set>

#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/io/handedness.h"
#include "rtcal/io/yaml_field.h"

#include "targets/tag_family.h"

namespace rtcal::targets {
namespace {

using io::Field;

void ReplaceAll(std::string& pattern, const std::string& key, const std::string& value) {
  for (std::size_t at = pattern.find(key); at != std::string::npos;
       at = pattern.find(key, at + value.size())) {
    pattern.replace(at, key.size(), value);
  }
}

std::string Substitute(std::string pattern, int id, int corner) {
  ReplaceAll(pattern, "{id}", std::to_string(id));
  if (corner >= 0) ReplaceAll(pattern, "{k}", std::to_string(corner));
  return pattern;
}

Eigen::Vector3d ReadPoint(const Field& f, double metres, io::Handedness handedness) {
  return io::ToRightHanded(metres * f.Vector3(), handedness);
}

// A tag with the field's default point names.
FieldTag NamedTag(const TargetField& field, int id) {
  FieldTag tag;
  tag.id = id;
  tag.centre_point = Substitute(field.centre_name, id, -1);
  for (int k = 0; k < 4; ++k) tag.corner_points[k] = Substitute(field.corner_name, id, k);
  return tag;
}

// Corner k of a tag centred at `centre` with the field's axes, tag_detector.h's numbering.
Eigen::Vector3d BoardCorner(const Eigen::Vector3d& centre, double size_m, int k) {
  constexpr double kSign[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  return centre + Eigen::Vector3d(kSign[k][0], kSign[k][1], 0.0) * (0.5 * size_m);
}

// The names of the features `measure` names, of one tag.
std::vector<std::string> MeasuredNames(const TargetField& field, const FieldTag& tag) {
  std::vector<std::string> names;
  if (field.measure != TagFeatures::kCorners) names.push_back(tag.centre_point);
  if (field.measure != TagFeatures::kCentre)
    names.insert(names.end(), tag.corner_points.begin(), tag.corner_points.end());
  return names;
}

FieldDots ParseDots(const Field& d) {
  d.OnlyKeys({"diameter", "centre", "point_name", "detector"});
  FieldDots dots;
  dots.diameter_m = d["diameter"].Length();
  if (!(dots.diameter_m > 0)) d["diameter"]["value"].Fail("must be > 0");
  if (d.Has("centre")) {
    dots.detector.method =
        d["centre"].Choice<DotCentreMethod>({{"grey-centroid", DotCentreMethod::kGreyCentroid},
                                             {"ellipse-fit", DotCentreMethod::kEllipseFit}});
  }
  dots.point_name = d.StringOr("point_name", dots.point_name);
  if (dots.point_name.find("{n}") == std::string::npos)
    d["point_name"].Fail("must contain {n}, or every dot would have one name");
  if (d.Has("detector")) {
    const Field t = d["detector"];
    t.OnlyKeys({"min_diameter_px", "max_diameter_px", "min_contrast", "min_axis_ratio",
                "max_ellipse_rms_px"});
    DotDetectorOptions& o = dots.detector;
    o.min_diameter_px = t.PositiveOr("min_diameter_px", o.min_diameter_px);
    o.max_diameter_px = t.PositiveOr("max_diameter_px", o.max_diameter_px);
    if (!(o.max_diameter_px > o.min_diameter_px))
      t["max_diameter_px"].Fail(fmt::format("must be > min_diameter_px ({})", o.min_diameter_px));
    o.min_contrast = t.PositiveOr("min_contrast", o.min_contrast);
    if (!(o.min_contrast < 1)) t["min_contrast"].Fail("must be < 1 (full scale)");
    o.min_axis_ratio = t.PositiveOr("min_axis_ratio", o.min_axis_ratio);
    if (!(o.min_axis_ratio <= 1)) t["min_axis_ratio"].Fail("must be <= 1");
    o.max_ellipse_rms_px = t.PositiveOr("max_ellipse_rms_px", o.max_ellipse_rms_px);
  }
  return dots;
}

// Scale bars join the project's distances; their ends must be points the field measures.
std::vector<ScaleBar> ParseScaleBars(const Field& list, const TargetField& field, int ncodes) {
  if (!list.IsSequence()) list.Fail("must be a list of scale bars");
  std::set<std::string> measured;
  for (int id = 0; id < ncodes; ++id) {
    if (const auto tag = field.Tag(id)) {
      for (auto& n : MeasuredNames(field, *tag)) measured.insert(std::move(n));
    }
  }
  std::vector<ScaleBar> bars;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Field b = list[i];
    b.OnlyKeys({"from", "to", "length", "sigma"});
    ScaleBar bar;
    bar.from = b["from"].String();
    bar.to = b["to"].String();
    for (const char* end : {"from", "to"}) {
      if (!measured.count(b[end].String())) {
        b[end].Fail(fmt::format("must name a measured point of the field's tags, got '{}'",
                                b[end].String()));
      }
    }
    if (bar.from == bar.to) b["to"].Fail("must differ from 'from'");
    bar.length_m = b["length"].Length();
    if (!(bar.length_m > 0)) b["length"]["value"].Fail("must be > 0");
    bar.sigma_m = b["sigma"].Length();
    if (!(bar.sigma_m > 0)) b["sigma"]["value"].Fail("must be > 0");
    bars.push_back(std::move(bar));
  }
  return bars;
}

TargetField ParseField(const Field& root, const std::filesystem::path& source) {
  root.OnlyKeys({"rtcal_targets", "name", "description", "family", "tag_size", "measure",
                 "point_names", "only_listed", "coordinates", "board", "tags", "dots",
                 "scale_bars"});
  root.RequireSchemaVersion("rtcal_targets", kTargetFieldSchemaVersion);
  TargetField field;
  field.path = source;
  field.name = root["name"].String();
  field.family = root.StringOr("family", field.family);
  internal::FamilyPtr family;
  try {
    family = internal::CreateFamily(field.family);
  } catch (const InvalidArgumentError& e) {
    root["family"].Fail(fmt::format("is not an apriltag family: {}", e.what()));
  }
  const int ncodes = static_cast<int>(family->ncodes);
  field.tag_size_m = root["tag_size"].Length();
  if (!(field.tag_size_m > 0)) root["tag_size"]["value"].Fail("must be > 0");
  if (root.Has("measure")) {
    field.measure = root["measure"].Choice<TagFeatures>(
        {{"centre", TagFeatures::kCentre},
         {"corners", TagFeatures::kCorners},
         {"centre_and_corners", TagFeatures::kCentreAndCorners}});
  }
  if (root.Has("point_names")) {
    const Field names = root["point_names"];
    names.OnlyKeys({"centre", "corner"});
    field.centre_name = names.StringOr("centre", field.centre_name);
    field.corner_name = names.StringOr("corner", field.corner_name);
    if (field.centre_name.find("{id}") == std::string::npos)
      names["centre"].Fail("must contain {id}, or every tag's centre would have one name");
    if (field.corner_name.find("{id}") == std::string::npos ||
        field.corner_name.find("{k}") == std::string::npos)
      names["corner"].Fail("must contain {id} and {k}, or corners would share names");
  }
  field.only_listed = root.BoolOr("only_listed", field.only_listed);
  double metres = 1.0;
  io::Handedness handedness = io::Handedness::kRight;
  if (root.Has("coordinates")) {
    const Field c = root["coordinates"];
    c.OnlyKeys({"unit", "handedness", "sigma"});
    metres = MetresPer(c["unit"].Unit());
    if (c.Has("handedness")) handedness = c["handedness"].Handedness();
    if (c.Has("sigma")) {
      field.sigma_m = c["sigma"].Length();
      if (!(field.sigma_m >= 0)) c["sigma"]["value"].Fail("must be >= 0");
    }
  }
  auto check_id = [ncodes, &field](const Field& f) {
    const int id = f.Int();
    if (id < 0 || id >= ncodes)
      f.Fail(fmt::format("must be a tag id of {} (0 … {}), got {}", field.family, ncodes - 1, id));
    return id;
  };
  std::set<int> board_ids;
  if (root.Has("board")) {
    const Field b = root["board"];
    b.OnlyKeys({"columns", "rows", "first_id", "pitch", "origin"});
    const int columns = b["columns"].Int();
    const int rows = b["rows"].Int();
    if (columns < 1) b["columns"].Fail("must be >= 1");
    if (rows < 1) b["rows"].Fail("must be >= 1");
    const int first = b.Has("first_id") ? check_id(b["first_id"]) : 0;
    // In 64 bits: columns × rows of a mistyped file would overflow an int (and wrap past the check).
    const std::int64_t ids = std::int64_t{columns} * rows;
    if (first + ids > ncodes)
      b.Fail(fmt::format("needs ids {} … {}, beyond the family's {}", first, first + ids - 1,
                         ncodes - 1));
    const double pitch = b["pitch"].Length();
    if (!(pitch > field.tag_size_m)) b["pitch"].Fail("must be larger than the tag size");
    const Eigen::Vector3d origin =
        b.Has("origin") ? ReadPoint(b["origin"], metres, handedness) : Eigen::Vector3d::Zero();
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < columns; ++c) {
        FieldTag tag = NamedTag(field, first + r * columns + c);
        tag.centre_m = origin + Eigen::Vector3d(c * pitch, r * pitch, 0.0);
        std::array<Eigen::Vector3d, 4> corners;
        for (int k = 0; k < 4; ++k) corners[k] = BoardCorner(*tag.centre_m, field.tag_size_m, k);
        tag.corners_m = corners;
        board_ids.insert(tag.id);
        field.tags[tag.id] = tag;
      }
    }
  }
  if (root.Has("tags")) {
    const Field list = root["tags"];
    if (!list.IsSequence()) list.Fail("must be a list of tags");
    std::set<int> listed;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Field t = list[i];
      t.OnlyKeys({"id", "point", "corner_points", "centre", "corners"});
      const int id = check_id(t["id"]);
      if (!listed.insert(id).second) t["id"].Fail(fmt::format("repeats tag id {}", id));
      FieldTag tag = field.tags.count(id) ? field.tags[id] : NamedTag(field, id);
      tag.centre_point = t.StringOr("point", tag.centre_point);
      if (t.Has("corner_points")) {
        const Field names = t["corner_points"];
        if (!names.IsSequence() || names.size() != 4)
          names.Fail("must list four point names, corners 0…3");
        for (int k = 0; k < 4; ++k) tag.corner_points[k] = names[k].String();
      }
      if ((t.Has("centre") || t.Has("corners")) && board_ids.count(id))
        t["id"].Fail(fmt::format("is on the board, which gives its coordinates already", id));
      if (t.Has("centre")) tag.centre_m = ReadPoint(t["centre"], metres, handedness);
      if (t.Has("corners")) {
        const Field c = t["corners"];
        if (!c.IsSequence() || c.size() != 4) c.Fail("must list the four corners 0…3");
        std::array<Eigen::Vector3d, 4> corners;
        for (int k = 0; k < 4; ++k) corners[k] = ReadPoint(c[k], metres, handedness);
        tag.corners_m = corners;
        // A tag's known centre is where its diagonals cross; the corners fix it.
        if (!tag.centre_m)
          tag.centre_m = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
      }
      field.tags[id] = tag;
    }
  }
  std::map<std::string, int> names;
  for (const auto& [id, tag] : field.tags) {
    for (const auto& n : MeasuredNames(field, tag)) {
      const auto [it, inserted] = names.emplace(n, id);
      if (!inserted) {
        root.Fail(fmt::format("names point '{}' twice (tags {} and {})", n, it->second, id));
      }
    }
  }
  if (root.Has("dots")) field.dots = ParseDots(root["dots"]);
  if (root.Has("scale_bars")) field.scale_bars = ParseScaleBars(root["scale_bars"], field, ncodes);
  return field;
}

}  // namespace

std::optional<FieldTag> TargetField::Tag(int id) const {
  const auto it = tags.find(id);
  if (it != tags.end()) return it->second;
  if (only_listed) return std::nullopt;
  return NamedTag(*this, id);
}

std::string FieldDots::PointName(int n) const {
  std::string name = point_name;
  ReplaceAll(name, "{n}", std::to_string(n));
  return name;
}

std::vector<KnownPoint> TargetField::KnownPoints() const {
  std::vector<KnownPoint> known;
  for (const auto& [id, tag] : tags) {
    if (measure != TagFeatures::kCorners && tag.centre_m)
      known.push_back({tag.centre_point, *tag.centre_m});
    if (measure != TagFeatures::kCentre && tag.corners_m) {
      for (int k = 0; k < 4; ++k) known.push_back({tag.corner_points[k], (*tag.corners_m)[k]});
    }
  }
  return known;
}

TargetField ReadTargetField(const std::filesystem::path& path) {
  return ParseField(io::Field::LoadFile(path, "target definition file"), path);
}

TargetField ParseTargetField(const std::string& yaml_text, const std::filesystem::path& source) {
  return ParseField(io::Field::Parse(yaml_text, source.string()), source);
}

}  // namespace rtcal::targets
