#include "rtcal/io/colmap_text.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {

namespace fs = std::filesystem;

int ColmapParameterCount(const std::string& model) noexcept {
  // COLMAP's src/colmap/sensor/models.h, every model it defines.
  struct Entry {
    const char* name;
    int params;
  };
  static constexpr Entry kModels[] = {
      {"SIMPLE_PINHOLE", 3},
      {"PINHOLE", 4},
      {"SIMPLE_RADIAL", 4},
      {"RADIAL", 5},
      {"OPENCV", 8},
      {"OPENCV_FISHEYE", 8},
      {"FULL_OPENCV", 12},
      {"FOV", 5},
      {"SIMPLE_RADIAL_FISHEYE", 4},
      {"RADIAL_FISHEYE", 5},
      {"THIN_PRISM_FISHEYE", 12},
      {"RAD_TAN_THIN_PRISM_FISHEYE", 16},
  };
  for (const Entry& entry : kModels) {
    if (model == entry.name) return entry.params;
  }
  return -1;
}

namespace {

// One line of a file, split at white space, with where it came from.
struct Line {
  int number = 0;
  std::vector<std::string_view> tokens;
};

std::vector<std::string_view> SplitWhiteSpace(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t at = 0;
  auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  };
  while (at < line.size()) {
    while (at < line.size() && is_space(line[at])) ++at;
    const std::size_t begin = at;
    while (at < line.size() && !is_space(line[at])) ++at;
    if (at > begin) tokens.push_back(line.substr(begin, at - begin));
  }
  return tokens;
}

bool IsCommentOrBlank(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r\v\f");
  return first == std::string_view::npos || line[first] == '#';
}

// The lines of `text`, numbered from 1, without their line breaks.
class LineReader {
 public:
  LineReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
    if (text_.find('\0') != std::string_view::npos) {
      throw InputError("the COLMAP file holds a NUL byte; expected text", {file_, 0, 0, ""});
    }
  }
  bool Next(std::string_view* line) {
    if (at_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', at_), text_.size());
    *line = text_.substr(at_, end - at_);
    at_ = end + 1;
    ++number_;
    return true;
  }
  // The next line that is neither a comment nor blank.
  bool NextData(Line* line) {
    std::string_view text;
    while (Next(&text)) {
      if (IsCommentOrBlank(text)) continue;
      line->number = number_;
      line->tokens = SplitWhiteSpace(text);
      return true;
    }
    return false;
  }
  int number() const { return number_; }
  const std::string& file() const { return file_; }

 private:
  std::string_view text_;
  std::string file_;
  std::size_t at_ = 0;
  int number_ = 0;
};

// Reads the fields of one line in order, each error naming the line and the field.
class FieldReader {
 public:
  FieldReader(const Line& line, const std::string& file) : line_(line), file_(file) {}

  InputLocation Where(const std::string& field) const { return {file_, line_.number, 0, field}; }
  bool AtEnd() const { return next_ >= line_.tokens.size(); }
  std::size_t Remaining() const { return line_.tokens.size() - next_; }

  std::string_view Token(const std::string& field) {
    if (AtEnd()) {
      throw InputError(fmt::format("the line ends before {}", field), Where(field));
    }
    return line_.tokens[next_++];
  }
  double Number(const std::string& field) {
    const std::string_view token = Token(field);
    const std::optional<double> value = ParseNumber(token);
    if (!value) {
      throw InputError(fmt::format("expected a finite number, got '{}'", token), Where(field));
    }
    return *value;
  }
  std::uint64_t Unsigned(const std::string& field, std::uint64_t max) {
    const std::string_view token = Token(field);
    const std::optional<std::uint64_t> value = ParseUnsigned(token);
    if (!value || *value > max) {
      throw InputError(fmt::format("expected a whole number from 0 to {}, got '{}'", max, token),
                       Where(field));
    }
    return *value;
  }
  std::int64_t Point3dId(const std::string& field) {
    const std::string_view token = Token(field);
    const std::optional<std::int64_t> value = ParseInteger(token);
    if (!value || *value < -1) {
      throw InputError(
          fmt::format("expected a 3-D point id (a whole number ≥ 0, or −1 for none), got '{}'",
                      token),
          Where(field));
    }
    return *value;
  }
  void ExpectEnd(const std::string& what) const {
    if (!AtEnd()) {
      throw InputError(fmt::format("unexpected '{}' after {}", line_.tokens[next_], what),
                       Where(""));
    }
  }

 private:
  const Line& line_;
  const std::string& file_;
  std::size_t next_ = 0;
};

constexpr std::uint64_t kMaxUint32 = std::numeric_limits<std::uint32_t>::max();

template <typename Id>
void CheckUnique(std::unordered_map<Id, std::size_t>& index, Id id, std::size_t position,
                 const InputLocation& where, const char* what) {
  if (!index.emplace(id, position).second) {
    throw InputError(fmt::format("{} id {} appears twice; expected unique ids", what, id), where);
  }
}

std::vector<ColmapCamera> ParseCameras(std::string_view text, const std::string& file) {
  std::vector<ColmapCamera> cameras;
  std::unordered_map<std::uint32_t, std::size_t> ids;
  LineReader lines(text, file);
  Line line;
  while (lines.NextData(&line)) {
    FieldReader fields(line, file);
    ColmapCamera camera;
    camera.line = line.number;
    camera.id = static_cast<std::uint32_t>(fields.Unsigned("CAMERA_ID", kMaxUint32));
    camera.model = std::string(fields.Token("MODEL"));
    const int count = ColmapParameterCount(camera.model);
    if (count < 0) {
      throw InputError(fmt::format("unknown COLMAP camera model '{}'", camera.model),
                       fields.Where("MODEL"));
    }
    camera.width = fields.Unsigned("WIDTH", kMaxUint32);
    camera.height = fields.Unsigned("HEIGHT", kMaxUint32);
    if (camera.width == 0 || camera.height == 0) {
      throw InputError("the image size must be at least 1 × 1 pixel", fields.Where("WIDTH"));
    }
    if (fields.Remaining() != static_cast<std::size_t>(count)) {
      throw InputError(fmt::format("model {} has {} parameters, got {}", camera.model, count,
                                   fields.Remaining()),
                       fields.Where("PARAMS"));
    }
    for (int k = 0; k < count; ++k) {
      camera.params.push_back(fields.Number(fmt::format("PARAMS[{}]", k)));
    }
    CheckUnique(ids, camera.id, cameras.size(), fields.Where("CAMERA_ID"), "camera");
    cameras.push_back(std::move(camera));
  }
  return cameras;
}

std::vector<ColmapImage> ParseImages(std::string_view text, const std::string& file) {
  std::vector<ColmapImage> images;
  std::unordered_map<std::uint32_t, std::size_t> ids;
  std::unordered_map<std::string, int> names;  // COLMAP's image names are unique too
  LineReader lines(text, file);
  Line line;
  while (lines.NextData(&line)) {
    FieldReader fields(line, file);
    ColmapImage image;
    image.line = line.number;
    image.id = static_cast<std::uint32_t>(fields.Unsigned("IMAGE_ID", kMaxUint32));
    Eigen::Vector4d q;  // w, x, y, z
    for (int k = 0; k < 4; ++k) q[k] = fields.Number(fmt::format("Q{}", "WXYZ"[k]));
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw InputError(
          fmt::format("the rotation quaternion has length {:.9g}; expected a unit quaternion",
                      q.norm()),
          fields.Where("QW"));
    }
    // A quaternion written from a unit one is unit to rounding: kept as it is, so that a model
    // reads back bit for bit; a shorter text is normalised, as COLMAP normalises.
    if (std::abs(q.squaredNorm() - 1.0) > 1e-15) q.normalize();
    image.cam_from_world.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    for (int k = 0; k < 3; ++k) {
      image.cam_from_world.translation[k] = fields.Number(fmt::format("T{}", "XYZ"[k]));
    }
    image.camera_id = static_cast<std::uint32_t>(fields.Unsigned("CAMERA_ID", kMaxUint32));
    image.name = std::string(fields.Token("NAME"));
    fields.ExpectEnd("NAME (COLMAP's image names hold no white space)");
    if (const auto [first, inserted] = names.emplace(image.name, image.line); !inserted) {
      throw InputError(fmt::format("image name '{}' appears twice (first on line {}); expected "
                                   "unique names",
                                   image.name, first->second),
                       fields.Where("NAME"));
    }
    CheckUnique(ids, image.id, images.size(), fields.Where("IMAGE_ID"), "image");

    // The second line belongs to the image whatever it holds (COLMAP's reader takes it as it
    // is); it may be empty, or missing at the end of the file.
    std::string_view points_text;
    Line points_line;
    points_line.number = lines.number() + 1;
    if (lines.Next(&points_text)) points_line.tokens = SplitWhiteSpace(points_text);
    if (points_line.tokens.size() % 3 != 0) {
      throw InputError(
          fmt::format("image {}'s 2-D points come in threes (X, Y, POINT3D_ID); got {} values",
                      image.id, points_line.tokens.size()),
          {file, points_line.number, 0, "POINTS2D"});
    }
    FieldReader point_fields(points_line, file);
    image.points.resize(points_line.tokens.size() / 3);
    for (std::size_t i = 0; i < image.points.size(); ++i) {
      const std::string field = fmt::format("POINTS2D[{}]", i);
      image.points[i].xy.x() = point_fields.Number(field + ".X");
      image.points[i].xy.y() = point_fields.Number(field + ".Y");
      image.points[i].point3d_id = point_fields.Point3dId(field + ".POINT3D_ID");
    }
    images.push_back(std::move(image));
  }
  return images;
}

std::vector<ColmapPoint3D> ParsePoints(std::string_view text, const std::string& file) {
  std::vector<ColmapPoint3D> points;
  std::unordered_map<std::uint64_t, std::size_t> ids;
  LineReader lines(text, file);
  Line line;
  while (lines.NextData(&line)) {
    FieldReader fields(line, file);
    ColmapPoint3D point;
    point.line = line.number;
    // COLMAP's −1 ("none") must stay distinguishable: the largest id is not accepted.
    point.id = fields.Unsigned("POINT3D_ID", std::numeric_limits<std::int64_t>::max());
    for (int k = 0; k < 3; ++k) point.xyz[k] = fields.Number(std::string(1, "XYZ"[k]));
    for (int k = 0; k < 3; ++k) {
      point.rgb[k] = static_cast<std::uint8_t>(fields.Unsigned(std::string(1, "RGB"[k]), 255));
    }
    point.error = fields.Number("ERROR");
    if (fields.Remaining() % 2 != 0) {
      throw InputError("the track comes in pairs (IMAGE_ID, POINT2D_IDX); got an odd count",
                       fields.Where("TRACK"));
    }
    point.track.resize(fields.Remaining() / 2);
    for (std::size_t i = 0; i < point.track.size(); ++i) {
      const std::string field = fmt::format("TRACK[{}]", i);
      point.track[i].image_id =
          static_cast<std::uint32_t>(fields.Unsigned(field + ".IMAGE_ID", kMaxUint32));
      point.track[i].point2d_index =
          static_cast<std::uint32_t>(fields.Unsigned(field + ".POINT2D_IDX", kMaxUint32));
    }
    CheckUnique(ids, point.id, points.size(), fields.Where("POINT3D_ID"), "3-D point");
    points.push_back(std::move(point));
  }
  return points;
}

// Every reference resolves and the images' 2-D points and the points' tracks say the same.
void CheckReferences(const ColmapModel& model, const std::string& images_file,
                     const std::string& points_file) {
  std::unordered_map<std::uint32_t, std::size_t> camera_index;
  for (std::size_t i = 0; i < model.cameras.size(); ++i) camera_index[model.cameras[i].id] = i;
  std::unordered_map<std::uint32_t, std::size_t> image_index;
  for (std::size_t i = 0; i < model.images.size(); ++i) image_index[model.images[i].id] = i;
  std::unordered_map<std::uint64_t, std::size_t> point_index;
  for (std::size_t i = 0; i < model.points.size(); ++i) point_index[model.points[i].id] = i;

  std::vector<std::vector<bool>> tracked(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const ColmapImage& image = model.images[i];
    if (camera_index.count(image.camera_id) == 0) {
      throw InputError(fmt::format("image {} names camera {}, which cameras.txt does not list",
                                   image.id, image.camera_id),
                       {images_file, image.line, 0, "CAMERA_ID"});
    }
    tracked[i].assign(image.points.size(), false);
    for (std::size_t k = 0; k < image.points.size(); ++k) {
      const std::int64_t id = image.points[k].point3d_id;
      if (id >= 0 && point_index.count(static_cast<std::uint64_t>(id)) == 0) {
        throw InputError(
            fmt::format("image {}'s 2-D point {} belongs to 3-D point {}, which points3D.txt "
                        "does not list",
                        image.id, k, id),
            {images_file, image.line + 1, 0, fmt::format("POINTS2D[{}].POINT3D_ID", k)});
      }
    }
  }
  for (const ColmapPoint3D& point : model.points) {
    for (std::size_t t = 0; t < point.track.size(); ++t) {
      const ColmapTrackElement& element = point.track[t];
      const InputLocation where{points_file, point.line, 0, fmt::format("TRACK[{}]", t)};
      const auto image = image_index.find(element.image_id);
      if (image == image_index.end()) {
        throw InputError(fmt::format("3-D point {}'s track names image {}, which images.txt "
                                     "does not list",
                                     point.id, element.image_id),
                         where);
      }
      const ColmapImage& seen_in = model.images[image->second];
      if (element.point2d_index >= seen_in.points.size() ||
          seen_in.points[element.point2d_index].point3d_id != static_cast<std::int64_t>(point.id)) {
        throw InputError(fmt::format("3-D point {}'s track names 2-D point {} of image {}, which "
                                     "does not belong to it in images.txt",
                                     point.id, element.point2d_index, element.image_id),
                         where);
      }
      auto&& seen = tracked[image->second][element.point2d_index];
      if (seen) {
        throw InputError(fmt::format("3-D point {}'s track names 2-D point {} of image {} twice",
                                     point.id, element.point2d_index, element.image_id),
                         where);
      }
      seen = true;
    }
  }
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const ColmapImage& image = model.images[i];
    for (std::size_t k = 0; k < image.points.size(); ++k) {
      if (image.points[k].point3d_id >= 0 && !tracked[i][k]) {
        throw InputError(fmt::format("image {}'s 2-D point {} belongs to 3-D point {}, whose "
                                     "track in points3D.txt does not list it",
                                     image.id, k, image.points[k].point3d_id),
                         {images_file, image.line + 1, 0, fmt::format("POINTS2D[{}]", k)});
      }
    }
  }
}

}  // namespace

ColmapModel ParseColmapModel(const std::string& cameras_text, const std::string& images_text,
                             const std::string& points3d_text, const fs::path& directory) {
  const std::string cameras_file = (directory / "cameras.txt").string();
  const std::string images_file = (directory / "images.txt").string();
  const std::string points_file = (directory / "points3D.txt").string();
  ColmapModel model;
  model.cameras = ParseCameras(cameras_text, cameras_file);
  model.images = ParseImages(images_text, images_file);
  model.points = ParsePoints(points3d_text, points_file);
  CheckReferences(model, images_file, points_file);
  return model;
}

ColmapModel ReadColmapModel(const fs::path& directory) {
  // One after the other: a missing file is reported in the files' order.
  const std::string cameras = ReadRegularFile(directory / "cameras.txt", "COLMAP model file");
  const std::string images = ReadRegularFile(directory / "images.txt", "COLMAP model file");
  const std::string points = ReadRegularFile(directory / "points3D.txt", "COLMAP model file");
  return ParseColmapModel(cameras, images, points, directory);
}

// --- Writing ---------------------------------------------------------------------------------

namespace {

// What the writers write must read back: a value the reader would refuse is refused here.
void RequireFinite(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw InvalidArgumentError(what, "a finite number (COLMAP's files hold no others)",
                               fmt::format("{}", value));
  }
}

// The mean of `size()` over `items` (the header's "mean observations per image", "mean track
// length"); 0 for none.
template <typename Items, typename Size>
double MeanPerItem(const Items& items, Size size) {
  std::size_t total = 0;
  for (const auto& item : items) total += size(item);
  return items.empty() ? 0.0 : static_cast<double>(total) / static_cast<double>(items.size());
}

}  // namespace

std::string ColmapCamerasText(const ColmapModel& model) {
  std::string out = fmt::format(
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      "# Number of cameras: {}\n",
      model.cameras.size());
  auto to = std::back_inserter(out);
  for (const ColmapCamera& camera : model.cameras) {
    const int count = ColmapParameterCount(camera.model);
    if (count < 0 || static_cast<std::size_t>(count) != camera.params.size()) {
      throw InvalidArgumentError(
          fmt::format("camera {}", camera.id), "a COLMAP model with its number of parameters",
          fmt::format("{} with {} parameters", camera.model, camera.params.size()));
    }
    fmt::format_to(to, "{} {} {} {}", camera.id, camera.model, camera.width, camera.height);
    for (double p : camera.params) {
      RequireFinite(p, fmt::format("camera {} parameter", camera.id));
      fmt::format_to(to, " {}", p);
    }
    out += '\n';
  }
  return out;
}

std::string ColmapImagesText(const ColmapModel& model) {
  const double mean =
      MeanPerItem(model.images, [](const ColmapImage& image) { return image.points.size(); });
  std::string out = fmt::format(
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: {}, mean observations per image: {}\n",
      model.images.size(), mean);
  auto to = std::back_inserter(out);
  for (const ColmapImage& image : model.images) {
    if (image.name.empty() || SplitWhiteSpace(image.name).size() != 1 ||
        image.name.find('\n') != std::string::npos) {
      throw InvalidArgumentError(fmt::format("image {} name", image.id),
                                 "a name without white space (COLMAP's grammar)",
                                 fmt::format("'{}'", image.name));
    }
    const Eigen::Quaterniond& q = image.cam_from_world.rotation;
    const Eigen::Vector3d& t = image.cam_from_world.translation;
    RequireFinite(q.coeffs().sum() + t.sum(), fmt::format("image {} pose", image.id));
    fmt::format_to(to, "{} {} {} {} {} {} {} {} {} {}\n", image.id, q.w(), q.x(), q.y(), q.z(),
                   t.x(), t.y(), t.z(), image.camera_id, image.name);
    for (std::size_t k = 0; k < image.points.size(); ++k) {
      const ColmapPoint2D& point = image.points[k];
      RequireFinite(point.xy.sum(), fmt::format("image {} 2-D point {}", image.id, k));
      fmt::format_to(to, "{}{} {} {}", k == 0 ? "" : " ", point.xy.x(), point.xy.y(),
                     point.point3d_id);
    }
    out += '\n';
  }
  return out;
}

std::string ColmapPoints3DText(const ColmapModel& model) {
  const double mean =
      MeanPerItem(model.points, [](const ColmapPoint3D& point) { return point.track.size(); });
  std::string out = fmt::format(
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      "# Number of points: {}, mean track length: {}\n",
      model.points.size(), mean);
  auto to = std::back_inserter(out);
  for (const ColmapPoint3D& point : model.points) {
    RequireFinite(point.xyz.sum() + point.error, fmt::format("3-D point {}", point.id));
    fmt::format_to(to, "{} {} {} {} {} {} {} {}", point.id, point.xyz.x(), point.xyz.y(),
                   point.xyz.z(), point.rgb[0], point.rgb[1], point.rgb[2], point.error);
    for (const ColmapTrackElement& element : point.track) {
      fmt::format_to(to, " {} {}", element.image_id, element.point2d_index);
    }
    out += '\n';
  }
  return out;
}

std::vector<fs::path> WriteColmapModel(const ColmapModel& model, const fs::path& directory) {
  // Every text first, so that a model that cannot be written leaves no file behind.
  const std::string texts[] = {ColmapCamerasText(model), ColmapImagesText(model),
                               ColmapPoints3DText(model)};
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    throw OutputError(fmt::format("cannot create the directory: {}", error.message()),
                      directory.string());
  }
  const std::vector<fs::path> files = {directory / "cameras.txt", directory / "images.txt",
                                       directory / "points3D.txt"};
  for (std::size_t k = 0; k < files.size(); ++k) WriteFileAtomically(files[k], texts[k]);
  return files;
}

}  // namespace rtcal::io
