// Rig files (rtcal/io/rig_file.h).

#include "rtcal/io/rig_file.h"

#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "rtcal/core/error.h"
#include "rtcal/core/rigid.h"
#include "rtcal/io/yaml_field.h"
#include "rtcal/io/yaml_writer.h"

namespace rtcal::io {
namespace {

constexpr const char* kFrames = "right-handed";

std::vector<double> AsList(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// A covariance of (small rotation, translation) with the translation's rows and columns times
// `scale` (a change of length unit).
Eigen::Matrix<double, 6, 6> ScaledCovariance(const Eigen::Matrix<double, 6, 6>& covariance,
                                             double scale) {
  Eigen::Matrix<double, 6, 1> s;
  s << Eigen::Vector3d::Ones(), Eigen::Vector3d::Constant(scale);
  return s.asDiagonal() * covariance * s.asDiagonal();
}

Rig RigFromField(const Field& root, const std::string& source) {
  root.OnlyKeys({"rtcal_rig", "name", "units", "frames", "reference", "cameras"});
  root.RequireSchemaVersion("rtcal_rig", 1);
  Rig rig;
  rig.source = source;
  rig.name = root["name"].String();
  const Field units = root["units"];
  units.OnlyKeys({"length", "angle"});
  if (units["angle"].String() != "rad") units["angle"].Fail("must be rad");
  double scale = 1.0;
  if (units["length"].String() == "squares") {
    rig.in_squares = true;
  } else {
    rig.unit = units["length"].Unit();
    scale = MetresPer(rig.unit);
  }
  if (root["frames"].String() != kFrames) root["frames"].Fail("must be right-handed");
  rig.reference = root["reference"].String();
  const Field cameras = root["cameras"];
  if (!cameras.IsSequence() || cameras.size() == 0) cameras.Fail("must be a non-empty list");
  std::set<std::string> ids;
  bool has_reference = false;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const Field c = cameras[i];
    c.OnlyKeys({"id", "calibration", "cam_from_ref"});
    RigCamera camera;
    camera.id = c["id"].String();
    if (!ids.insert(camera.id).second) c["id"].Fail("repeats the id '" + camera.id + "'");
    camera.calibration = c["calibration"].String();
    if (camera.id == rig.reference) {
      has_reference = true;
      if (c.Has("cam_from_ref")) c["cam_from_ref"].Fail("is not given for the reference camera");
    } else {
      const Field pose = c["cam_from_ref"];
      pose.OnlyKeys({"rotation_vector", "translation", "sigma", "covariance"});
      camera.cam_from_ref.rotation = RotationFromVector(pose["rotation_vector"].Vector3());
      camera.cam_from_ref.translation = pose["translation"].Vector3() * scale;
      const std::vector<double> covariance = pose["covariance"].Numbers(36);
      const Eigen::Matrix<double, 6, 6> sym =  // written row by row
          Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(covariance.data());
      if ((sym - sym.transpose()).cwiseAbs().maxCoeff() > 1e-12 * sym.cwiseAbs().maxCoeff() ||
          (sym.diagonal().array() < 0).any()) {
        pose["covariance"].Fail("must be symmetric with a non-negative diagonal");
      }
      camera.covariance = ScaledCovariance(sym, scale);
    }
    rig.cameras.push_back(std::move(camera));
  }
  if (!has_reference) root["reference"].Fail("names no camera of the list");
  return rig;
}

}  // namespace

std::filesystem::path Rig::CalibrationPath(std::size_t index) const {
  const std::filesystem::path file(cameras.at(index).calibration);
  return file.is_absolute() ? file : std::filesystem::path(source).parent_path() / file;
}

Rig ReadRigFile(const std::filesystem::path& path) {
  return RigFromField(Field::LoadFile(path, "rig file"), path.string());
}

Rig ParseRigFile(const std::string& yaml_text, const std::string& source) {
  return RigFromField(Field::Parse(yaml_text, source), source);
}

std::string RigFileYaml(const Rig& rig) {
  std::set<std::string> ids;
  bool has_reference = false;
  for (const RigCamera& c : rig.cameras) {
    if (!ids.insert(c.id).second) throw InvalidArgumentError("rig camera id", "unique", c.id);
    has_reference = has_reference || c.id == rig.reference;
  }
  if (!has_reference) {
    throw InvalidArgumentError("rig reference", "one of the rig's cameras", rig.reference);
  }
  const double scale = rig.in_squares ? 1.0 : 1.0 / MetresPer(rig.unit);
  YamlWriter out;
  out.BeginMap();
  out.Key("rtcal_rig").Value(1);
  out.Key("name").Value(rig.name);
  out.Key("units").BeginMap(YamlWriter::Style::kFlow);
  out.Key("length").Value(rig.in_squares ? "squares" : LengthUnitSymbol(rig.unit));
  out.Key("angle").Value("rad");
  out.EndMap();
  out.Key("frames").Value(kFrames);
  out.Key("reference").Value(rig.reference);
  out.Key("cameras").BeginList();
  for (const RigCamera& c : rig.cameras) {
    out.BeginMap();
    out.Key("id").Value(c.id);
    out.Key("calibration").Value(c.calibration);
    if (c.id != rig.reference) {
      out.Key("cam_from_ref").BeginMap();
      const Eigen::AngleAxisd aa(c.cam_from_ref.rotation.normalized());
      out.Key("rotation_vector").Numbers(AsList(aa.axis() * aa.angle()));
      out.Key("translation").Numbers(AsList(c.cam_from_ref.translation * scale));
      const Eigen::Matrix<double, 6, 6> covariance = ScaledCovariance(c.covariance, scale);
      const Eigen::VectorXd sigma = covariance.diagonal().cwiseSqrt();
      out.Key("sigma").BeginMap(YamlWriter::Style::kFlow);
      out.Key("rotation").Numbers(AsList(sigma.head<3>()));
      out.Key("translation").Numbers(AsList(sigma.tail<3>()));
      out.EndMap();
      const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> rows = covariance;  // row by row
      out.Key("covariance").Numbers({rows.data(), rows.data() + rows.size()});
      out.EndMap();
    }
    out.EndMap();
  }
  out.EndList();
  out.EndMap();
  return fmt::format(
             "# rtcal rig file (rtcal/io/rig_file.h, docs/calibration.md): cam_from_ref maps the\n"
             "# reference camera's frame into each camera's; covariance of (small rotation, "
             "translation).\n") +
         out.str() + "\n";
}

}  // namespace rtcal::io
