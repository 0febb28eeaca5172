#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rtcal/core/enum_name.h"
#include "rtcal/io/text_table.h"
#include "rtcal/sim/simulate.h"

namespace rtcal::sim {
namespace {

using Json = nlohmann::ordered_json;

// `value` written as `text` and read back, through io's locale-independent ParseNumber rather
// than std::stod, which follows the C locale (under a comma-decimal one it read "5.4864" as 5).
// A non-finite value, which has no number text, stays as it is.
double ReadBack(double value, const std::string& text) {
  const double rounded = io::ParseNumber(text).value_or(value);
  return rounded == 0.0 ? 0.0 : rounded;  // no "-0.0"
}
// Rounded to `decimals` places so that truth.json states what is meaningful and reads the same
// on every run: 1e-10 m is far below any measurement the simulator makes. Rounded through the
// decimal text, so that the JSON writer's shortest form is that text ("6.0078", not
// "6.0078000000000005").
double Round(double value, int decimals) {
  return ReadBack(value, fmt::format("{:.{}f}", value, decimals));
}
// To 12 significant digits (camera parameters span 1e-3 m to 1e2 m⁻²).
double Significant(double value) { return ReadBack(value, fmt::format("{:.12g}", value)); }
Json Vector(const Eigen::VectorXd& v, int decimals) {
  Json array = Json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) array.push_back(Round(v[k], decimals));
  return array;
}
constexpr int kLengthQuantum = 10;  // decimals of metres
constexpr int kUnitQuantum = 12;    // decimals of quaternions and affine coefficients

const char* DeviationName(DeviationKind kind) {
  static constexpr const char* kNames[] = {"none", "table", "random"};
  return EnumName<DeviationKind::kRandom>(kNames, kind, "none");
}

}  // namespace

std::string TruthJson(const Truth& truth) {
  Json root;
  root["schema"] = "rtcal.truth/1";
  root["scenario"] = truth.scenario_name;
  root["seed"] = truth.seed;
  root["frame"] =
      truth.flat ? "world: right-handed, metres, the model's plane z = 0, z up out of it"
                 : "world: right-handed, metres, origin at the design vertex, z along the axis";
  root["reflector"] = {
      {"design_focal_length_m", Round(truth.design_focal_length_m, kLengthQuantum)},
      {"diameter_m", Round(truth.diameter_m, kLengthQuantum)},
      {"best_fit_focal_length_m", truth.best_fit_focal_length_m
                                      ? Json(Round(*truth.best_fit_focal_length_m, 9))
                                      : Json(nullptr)},
      {"deviations", DeviationName(truth.deviations)}};

  Json points = Json::array();
  for (const TruePoint& p : truth.points) {
    points.push_back({{"id", p.id},
                      {"role", p.role == PointRole::kTarget ? "target" : "foreground"},
                      {"position_m", Vector(p.position_m, kLengthQuantum)},
                      {"dz_m", Round(p.dz_m, kLengthQuantum)}});
  }
  root["points"] = points;

  Json cameras = Json::array();
  for (const TrueCamera& c : truth.cameras) {
    Json parameters;
    for (int k = 0; k < camera::CollinearityModel::kNumParameters; ++k) {
      parameters[camera::CollinearityModel::ParameterName(
          static_cast<camera::CollinearityModel::Parameter>(k))] =
          Significant(c.model.parameters()[k]);
    }
    cameras.push_back({{"id", c.id}, {"parameters", parameters}});
  }
  root["cameras"] = cameras;

  Json images = Json::array();
  for (const TrueImage& i : truth.images) {
    Json image;
    image["id"] = i.id;
    image["camera"] = i.camera_id;
    Eigen::Quaterniond q = i.cam_from_world.rotation.normalized();
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two signs, always the same
    image["cam_from_world"] = {
        {"quaternion_wxyz", Vector(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), kUnitQuantum)},
        {"translation_m", Vector(i.cam_from_world.translation, kLengthQuantum)}};
    image["centre_m"] = Vector(i.cam_from_world.OriginOfBInA(), kLengthQuantum);
    if (i.comparator_from_image) {
      const auto& a = *i.comparator_from_image;
      image["comparator_from_image"] = {{Round(a(0, 0), kUnitQuantum), Round(a(0, 1), kUnitQuantum),
                                         Round(a(0, 2), kLengthQuantum)},
                                        {Round(a(1, 0), kUnitQuantum), Round(a(1, 1), kUnitQuantum),
                                         Round(a(1, 2), kLengthQuantum)}};
    }
    images.push_back(image);
  }
  root["images"] = images;

  Json control;
  control["rim"] = truth.rim_ids;
  control["centre"] = truth.centre_id.empty() ? Json(nullptr) : Json(truth.centre_id);
  control["azimuth"] =
      truth.azimuth_id.empty()
          ? Json(nullptr)
          : Json({{"point", truth.azimuth_id}, {"axis", truth.azimuth_axis == 0 ? "x" : "y"}});
  root["control"] = control;

  Json distances = Json::array();
  for (const TrueDistance& d : truth.distances) {
    distances.push_back({{"from", d.from},
                         {"to", d.to},
                         {"role", d.check ? "check" : "scale"},
                         {"true_m", Round(d.true_m, kLengthQuantum)},
                         {"taped_m", Round(d.taped_m, kLengthQuantum)},
                         {"sigma_m", Round(d.sigma_m, kLengthQuantum)}});
  }
  root["distances"] = distances;

  Json blunders = Json::array();
  for (const Blunder& b : truth.blunders) {
    blunders.push_back({{"image", b.image_id},
                        {"point", b.point_id},
                        {"offset_m", Vector(b.offset_m, kLengthQuantum)},
                        {"size_sigmas", Round(b.size_sigmas, 6)}});
  }
  root["blunders"] = blunders;
  return root.dump(2) + "\n";
}

}  // namespace rtcal::sim
