#include "rtcal/io/panel_layout.h"

#include <optional>

#include "rtcal/core/error.h"
#include "rtcal/core/units.h"
#include "rtcal/io/yaml_field.h"

namespace rtcal::io {
namespace {

using surface::Panel;
using surface::PanelLayout;

// The file's units: metres per length unit, radians per angle unit.
struct Units {
  double metres = 1;
  std::optional<double> radians;
  const Field* root = nullptr;

  double Angle(const Field& value) const {
    if (!radians) (*root).Fail("must give angle_unit (deg or rad) for its azimuths");
    return value.Number() * *radians;
  }
  Eigen::Vector2d Point(const Field& value) const { return value.Vector2() * metres; }
};

std::vector<Eigen::Vector2d> AdjusterFractions(const Field& a) {
  if (a.IsScalar()) {
    a.Choice({"corners"});
    return {{0, 0}, {0, 1}, {1, 0}, {1, 1}};
  }
  if (!a.IsSequence()) a.Fail("must be 'corners' or a list of [radial, azimuthal] fractions");
  std::vector<Eigen::Vector2d> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Eigen::Vector2d f = a[k].Vector2();
    if (!(f.minCoeff() >= 0 && f.maxCoeff() <= 1)) a[k].Fail("must be fractions in [0, 1]");
    out.push_back(f);
  }
  return out;
}

PanelLayout ReadRings(const Field& rings, const Units& units) {
  rings.OnlyKeys({"radii", "sectors", "start_azimuth", "adjusters"});
  std::vector<double> radii = rings["radii"].Numbers();
  for (double& r : radii) r *= units.metres;
  const Field sectors = rings["sectors"];
  if (!sectors.IsSequence()) sectors.Fail("must be a list of sector counts, one per ring");
  std::vector<int> counts;
  for (std::size_t k = 0; k < sectors.size(); ++k) {
    counts.push_back(sectors[k].Int("a whole number of sectors >= 1"));
  }
  const double start = rings.Has("start_azimuth") ? units.Angle(rings["start_azimuth"]) : 0.0;
  const std::vector<Eigen::Vector2d> fractions =
      rings.Has("adjusters") ? AdjusterFractions(rings["adjusters"])
                             : std::vector<Eigen::Vector2d>{{0, 0}, {0, 1}, {1, 0}, {1, 1}};
  try {
    return surface::RingSectorLayout(radii, counts, start, fractions);
  } catch (const InvalidArgumentError& e) {
    throw InputError(e.what(), rings.Where());
  }
}

Panel ReadPanel(const Field& p, const Units& units) {
  p.OnlyKeys({"id", "polygon", "sector", "adjusters"});
  Panel panel;
  panel.id = p["id"].String();
  if (p.Has("polygon") == p.Has("sector")) p.Fail("must give exactly one of polygon or sector");
  if (p.Has("polygon")) {
    panel.shape = Panel::Shape::kPolygon;
    const Field polygon = p["polygon"];
    if (!polygon.IsSequence()) polygon.Fail("must be a list of [x, y] vertices");
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      panel.polygon_m.push_back(units.Point(polygon[k]));
    }
  } else {
    const Field s = p["sector"];
    s.OnlyKeys({"inner", "outer", "start", "end"});
    panel.sector = {s["inner"].Number() * units.metres, s["outer"].Number() * units.metres,
                    units.Angle(s["start"]), units.Angle(s["end"])};
  }
  const Field adjusters = p["adjusters"];
  if (!adjusters.IsSequence()) adjusters.Fail("must be a list of {id, at: [x, y]}");
  for (std::size_t k = 0; k < adjusters.size(); ++k) {
    const Field a = adjusters[k];
    a.OnlyKeys({"id", "at"});
    panel.adjusters.push_back({a["id"].String(), units.Point(a["at"])});
  }
  return panel;
}

PanelLayout ReadLayout(const Field& root) {
  root.OnlyKeys({"rtcal_panels", "name", "frame", "unit", "angle_unit", "rings", "panels"});
  root.RequireSchemaVersion("rtcal_panels", 1);
  root["frame"].Choice({"dish"});
  Units units;
  units.root = &root;
  units.metres = MetresPer(root["unit"].Unit());
  if (root.Has("angle_unit")) {
    units.radians = root["angle_unit"].Choice<double>({{"deg", kDegree}, {"rad", 1.0}});
  }
  if (root.Has("rings") == root.Has("panels")) {
    root.Fail("must give exactly one of rings (rings × sectors) or panels (one by one)");
  }
  PanelLayout layout;
  // Where each panel was written, for the errors of the whole layout.
  std::vector<InputLocation> where;
  if (root.Has("rings")) {
    layout = ReadRings(root["rings"], units);
    where.assign(layout.panels.size(), root["rings"].Where());
  } else {
    const Field panels = root["panels"];
    if (!panels.IsSequence() || panels.size() == 0) panels.Fail("must be a non-empty list");
    for (std::size_t k = 0; k < panels.size(); ++k) {
      layout.panels.push_back(ReadPanel(panels[k], units));
      where.push_back(panels[k].Where());
    }
  }
  if (const auto problem = layout.FirstProblem()) {
    throw InputError(problem->message, problem->panel >= 0 ? where[problem->panel] : root.Where());
  }
  return layout;
}

}  // namespace

PanelLayout ReadPanelLayout(const std::filesystem::path& path) {
  return ReadLayout(Field::LoadFile(path, "panel layout file"));
}

PanelLayout ParsePanelLayout(const std::string& yaml_text, const std::string& source) {
  return ReadLayout(Field::Parse(yaml_text, source));
}

}  // namespace rtcal::io
