// OpenCV's calibration files (rtcal/io/camera_formats.h): written by cv::FileStorage, read by
// rtcal's own YAML reader and tinyxml2 (why: the comment above StorageValue).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <tinyxml2.h>

#include "rtcal/camera/opencv.h"
#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"
#include "rtcal/core/version.h"
#include "rtcal/io/camera_formats.h"
#include "rtcal/io/text_table.h"
#include "rtcal/io/yaml_field.h"

#include "io/camera_import.h"

namespace rtcal::io {
namespace {

constexpr const char* kFormatName = "OpenCV calibration";
// What a pixel count may be: as the rtcal-camera schema has it.
constexpr int kMaxPixels = 1000000;

// Reading. cv::FileStorage writes the files (below), but it does not read them: OpenCV 4.6's
// parsers, as Debian ships them, loop forever, read past their buffer or throw std::length_error
// on malformed input (found by fuzzing this reader; OpenCV has fixed some of these since, e.g.
// opencv#28619), and a calibration file may come from anywhere. The subset a calibration uses —
// scalars, a [width, height] sequence and !!opencv-matrix maps of rows, cols, dt and data — is
// read with rtcal's own YAML reader (io::Field) and tinyxml2, both fuzzed; the tests check it
// against what cv::FileStorage writes and reads.

// One value of the file: a YAML node, or an XML element.
class StorageValue {
 public:
  explicit StorageValue(Field yaml) : yaml_(std::move(yaml)) {}
  StorageValue(const tinyxml2::XMLElement* xml, std::string source)
      : xml_(xml), source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    if (yaml_) yaml_->Fail(problem);
    throw InputError(problem, {source_, xml_->GetLineNum(), 0, key});
  }
  // A map's member (a YAML key, an XML child element); nothing when it has none.
  std::optional<StorageValue> Member(const char* key) const {
    if (yaml_) {
      if (!yaml_->IsMap() || !yaml_->Has(key)) return std::nullopt;
      return StorageValue((*yaml_)[key]);
    }
    const tinyxml2::XMLElement* child = xml_->FirstChildElement(key);
    if (child == nullptr) return std::nullopt;
    if (child->NextSiblingElement(key) != nullptr) {
      throw InputError(fmt::format("'{}' is given twice", key),
                       {source_, child->NextSiblingElement(key)->GetLineNum(), 0, key});
    }
    return StorageValue(child, source_);
  }
  bool IsMap() const { return yaml_ ? yaml_->IsMap() : xml_->FirstChildElement() != nullptr; }
  // The texts of a scalar (one) or a sequence: a YAML sequence of scalars, or an XML element's
  // white-space separated text (OpenCV writes "640 480" for a sequence of numbers).
  std::vector<std::string> Texts(const std::string& key) const {
    std::vector<std::string> texts;
    if (yaml_) {
      if (yaml_->IsScalar()) return {yaml_->String()};
      if (!yaml_->IsSequence()) Fail(key, "must be a number or a sequence of numbers");
      for (std::size_t i = 0; i < yaml_->size(); ++i) {
        const Field item = (*yaml_)[i];
        if (!item.IsScalar()) item.Fail("must be a number");
        texts.push_back(item.String());
      }
      return texts;
    }
    if (xml_->FirstChildElement() != nullptr) Fail(key, "must be a number or numbers");
    const char* text = xml_->GetText();
    std::string word;
    for (const char* c = text ? text : "";; ++c) {
      if (*c == '\0' || *c == ' ' || *c == '\t' || *c == '\r' || *c == '\n') {
        if (!word.empty()) texts.push_back(word);
        word.clear();
        if (*c == '\0') break;
      } else {
        word += *c;
      }
    }
    return texts;
  }
  // OpenCV writes a matrix's doubles with up to 17 digits and a trailing '.' on whole numbers.
  std::vector<double> Numbers(const std::string& key) const {
    std::vector<double> numbers;
    for (const std::string& text : Texts(key)) {
      const std::optional<double> number = ParseNumber(text);
      if (!number) Fail(key, fmt::format("must hold finite numbers, got '{}'", text));
      numbers.push_back(*number);
    }
    return numbers;
  }

 private:
  std::optional<Field> yaml_;
  const tinyxml2::XMLElement* xml_ = nullptr;
  std::string source_;
};

// One value of the file with the key it was found under (the file's spelling).
struct Entry {
  std::string key;
  StorageValue node;
};

// OpenCV's YAML begins with "%YAML:1.0", a directive YAML itself spells "%YAML 1.0": the line is
// blanked, so that every other line keeps its number.
std::string WithoutOpenCvDirective(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string::npos || text.compare(start, 5, "%YAML") != 0) return text;
  const std::size_t end = text.find('\n', start);
  return text.substr(0, start) + (end == std::string::npos ? "" : text.substr(end));
}

class StorageReader {
 public:
  StorageReader(const std::string& text, const std::string& source) : source_(source) {
    const std::size_t start = text.find_first_not_of(" \t\r\n");
    if (start == std::string::npos) {
      throw InputError("not an OpenCV FileStorage document: it is empty", {source, 0, 0, ""});
    }
    if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n'));
      throw InputError("the file holds a NUL byte (is this a text file?)", {source, line, 0, ""});
    }
    if (text[start] == '<') {
      if (xml_.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
        throw InputError(fmt::format("not a well-formed XML document: {}", xml_.ErrorStr()),
                         {source, xml_.ErrorLineNum(), 0, ""});
      }
      const tinyxml2::XMLElement* root = xml_.RootElement();
      if (root == nullptr || std::string(root->Name()) != "opencv_storage") {
        throw InputError(
            "not an OpenCV FileStorage document: the XML root must be "
            "<opencv_storage>",
            {source, root ? root->GetLineNum() : 0, 0, ""});
      }
      root_.emplace(root, source);
    } else if (text.compare(start, 5, "%YAML") == 0) {
      root_.emplace(Field::Parse(WithoutOpenCvDirective(text), source));
      if (!root_->IsMap()) {
        throw InputError("not an OpenCV FileStorage document: the YAML must be a mapping",
                         {source, 0, 0, ""});
      }
    } else {
      throw InputError(
          "not an OpenCV FileStorage document: it begins with neither \"%YAML\" nor XML",
          {source, 0, 0, ""});
    }
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(problem, {source_, 0, 0, key});
  }

  // The one of `keys` the file gives; nothing when it gives none; an error when it gives two.
  std::optional<Entry> Find(std::initializer_list<const char*> keys) const {
    std::optional<Entry> found;
    for (const char* key : keys) {
      std::optional<StorageValue> node = root_->Member(key);
      if (!node) continue;
      if (found) node->Fail(key, fmt::format("the file gives both '{}' and '{}'", found->key, key));
      found = Entry{key, std::move(*node)};
    }
    return found;
  }

  Entry Require(std::initializer_list<const char*> keys) const {
    if (std::optional<Entry> entry = Find(keys)) return *entry;
    std::string others;
    for (const char* key : keys) {
      if (key != *keys.begin()) others += (others.empty() ? "" : ", ") + std::string(key);
    }
    Fail(*keys.begin(), fmt::format("the file has no '{}'{}", *keys.begin(),
                                    others.empty() ? "" : " (nor " + others + ")"));
  }

  // A 2-D matrix (an !!opencv-matrix in YAML, type_id="opencv-matrix" in XML): rows × cols
  // numbers of type dt, d (double) or f (float, read as OpenCV reads it: rounded to a float).
  cv::Mat Matrix(const Entry& entry) const {
    const auto member = [&](const char* name) {
      std::optional<StorageValue> value = entry.node.Member(name);
      if (!value) {
        entry.node.Fail(entry.key,
                        fmt::format("must be an OpenCV matrix (rows, cols, dt and data): it has "
                                    "no '{}'",
                                    name));
      }
      return *value;
    };
    if (!entry.node.IsMap()) {
      entry.node.Fail(entry.key, "must be an OpenCV matrix (rows, cols, dt and data)");
    }
    constexpr int kLargest = 16;  // a calibration's are 3 × 3 and up to 1 × 14
    const auto size = [&](const char* name) {
      const std::vector<double> value = member(name).Numbers(entry.key + "." + name);
      if (value.size() != 1 || value[0] != std::floor(value[0]) || value[0] < 1 ||
          value[0] > kLargest) {
        entry.node.Fail(entry.key,
                        fmt::format("'{}' must be a whole number from 1 to {}", name, kLargest));
      }
      return static_cast<int>(value[0]);
    };
    const int rows = size("rows");
    const int cols = size("cols");
    const std::vector<std::string> dt = member("dt").Texts(entry.key + ".dt");
    if (dt.size() != 1 || (dt[0] != "d" && dt[0] != "f")) {
      entry.node.Fail(entry.key, "'dt' must be d (double) or f (float)");
    }
    const std::vector<double> data = member("data").Numbers(entry.key + ".data");
    if (data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
      entry.node.Fail(entry.key, fmt::format("'data' must hold rows × cols = {} numbers, got {}",
                                             rows * cols, data.size()));
    }
    cv::Mat matrix(rows, cols, CV_64F);
    for (int i = 0; i < rows * cols; ++i) {
      const double value =
          dt[0] == "f" ? static_cast<double>(static_cast<float>(data[i])) : data[i];
      if (!std::isfinite(value)) {
        entry.node.Fail(entry.key, "'data' must hold numbers a float can hold");
      }
      matrix.at<double>(i / cols, i % cols) = value;
    }
    return matrix;
  }

  // A pixel count.
  int Pixels(const std::string& key, const std::string& text, const StorageValue& node) const {
    const std::optional<double> value = ParseNumber(text);
    if (!value || *value != std::floor(*value)) {
      node.Fail(key, value ? fmt::format("must be a whole number of pixels, got {}", *value)
                           : "must be a whole number of pixels");
    }
    if (*value < 1 || *value > kMaxPixels) {
      node.Fail(key, fmt::format("must be 1 … {} pixels, got {}", kMaxPixels, *value));
    }
    return static_cast<int>(*value);
  }
  int Pixels(const Entry& entry) const {
    const std::vector<std::string> texts = entry.node.Texts(entry.key);
    if (texts.size() != 1) entry.node.Fail(entry.key, "must be a whole number of pixels");
    return Pixels(entry.key, texts[0], entry.node);
  }

  // The image size: image_width and image_height, or a [width, height] sequence.
  std::pair<int, int> ImageSize() const {
    if (const std::optional<Entry> size = Find({"image_size", "imageSize"})) {
      if (Find({"image_width"}) || Find({"image_height"})) {
        size->node.Fail(size->key, fmt::format("the file gives both '{}' and "
                                               "image_width/image_height",
                                               size->key));
      }
      const std::vector<std::string> texts =
          size->node.IsMap() ? std::vector<std::string>{} : size->node.Texts(size->key);
      if (texts.size() != 2) size->node.Fail(size->key, "must be [width, height] in pixels");
      return {Pixels(size->key, texts[0], size->node), Pixels(size->key, texts[1], size->node)};
    }
    return {Pixels(Require({"image_width"})), Pixels(Require({"image_height"}))};
  }

 private:
  tinyxml2::XMLDocument xml_;
  std::optional<StorageValue> root_;
  std::string source_;
};

bool IsDistortionCount(int count) {
  constexpr int kCounts[] = {4, 5, 8, 12, 14};
  return std::find(std::begin(kCounts), std::end(kCounts), count) != std::end(kCounts);
}

camera::CameraCalibration ReadStorage(const std::string& text, const std::string& source,
                                      const CameraImportOptions& options) {
  const StorageReader file(text, source);
  const auto [width, height] = file.ImageSize();
  const Entry camera_matrix = file.Require({"camera_matrix", "cameraMatrix", "K"});
  const Entry distortion =
      file.Require({"distortion_coefficients", "distCoeffs", "dist_coeffs", "D"});
  const cv::Mat k = file.Matrix(camera_matrix);
  const cv::Mat d = file.Matrix(distortion);
  const int count = static_cast<int>(d.total()) * d.channels();
  if ((d.rows != 1 && d.cols != 1) || !IsDistortionCount(count)) {
    distortion.node.Fail(
        distortion.key,
        fmt::format("must be a row or a column of 4, 5, 8, 12 or 14 coefficients (k1, k2, p1, "
                    "p2[, k3 …]), got {} × {} with {} channel(s)",
                    d.rows, d.cols, d.channels()));
  }
  const camera::DigitalSensor sensor = detail::ImportedSensor(width, height, options);
  // The camera matrix alone first, so that each problem is reported at its own key; the
  // conversion (rtcal/camera/opencv.h) is the one check of both.
  try {
    camera::FromOpenCv(k, cv::Mat(), sensor);
  } catch (const InvalidArgumentError& e) {
    camera_matrix.node.Fail(camera_matrix.key, e.what());
  }
  std::optional<camera::CollinearityModel> model;
  try {
    model = camera::FromOpenCv(k, d, sensor);
  } catch (const InvalidArgumentError& e) {
    distortion.node.Fail(distortion.key, e.what());
  }
  return detail::ImportedCalibration(*model, sensor, options, source, kFormatName,
                                     {source, 0, 0, camera_matrix.key});
}

}  // namespace

camera::CameraCalibration ParseOpenCvCalibration(const std::string& text, const std::string& source,
                                                 const CameraImportOptions& options) {
  detail::CheckImportOptions(options);
  try {
    return ReadStorage(text, source, options);
  } catch (const cv::Exception& e) {
    // OpenCV's conversion of the matrices asserting on what it cannot take.
    throw InputError(fmt::format("OpenCV cannot take it: {}", e.err), {source, 0, 0, ""});
  }
}

camera::CameraCalibration ReadOpenCvCalibration(const std::filesystem::path& path,
                                                const CameraImportOptions& options) {
  detail::CheckImportOptions(options);
  return ParseOpenCvCalibration(ReadRegularFile(path, "OpenCV calibration file"), path.string(),
                                options);
}

std::string OpenCvCalibrationText(const camera::CameraCalibration& calibration,
                                  OpenCvStorageFormat format) {
  const std::string refused =
      fmt::format("camera '{}' cannot be written as an OpenCV calibration", calibration.name);
  if (calibration.kind != camera::CameraKind::kDigital || !calibration.sensor) {
    throw InvalidArgumentError(fmt::format(
        "{}: it is a {} camera, and OpenCV's model is in pixels of a digital camera's sensor",
        refused, camera::CameraKindName(calibration.kind)));
  }
  camera::OpenCvCamera opencv;
  try {
    opencv = camera::ToOpenCv(calibration.model, *calibration.sensor);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", refused, e.what()));
  }
  try {
    // MEMORY: the name only chooses the dialect; the text is written atomically by the caller.
    cv::FileStorage storage(format == OpenCvStorageFormat::kYaml ? ".yml" : ".xml",
                            cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    storage.writeComment(
        fmt::format("Camera calibration written by rtcal {} (OpenCV's pinhole "
                    "model, pixels; distortion k1, k2, p1, p2, k3)",
                    VersionString()));
    storage << "image_width" << calibration.sensor->width_px();
    storage << "image_height" << calibration.sensor->height_px();
    storage << "camera_matrix" << opencv.camera_matrix;
    // A column, as OpenCV's calibration sample writes what calibrateCamera returns.
    storage << "distortion_coefficients" << cv::Mat(opencv.dist_coeffs.t());
    return storage.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw InternalError(fmt::format("cv::FileStorage refused to write camera '{}': {}",
                                    calibration.name, e.what()));
  }
}

void WriteOpenCvCalibration(const camera::CameraCalibration& calibration,
                            const std::filesystem::path& path) {
  WriteFileAtomically(path, OpenCvCalibrationText(calibration, OpenCvStorageFormatOf(path)));
}

}  // namespace rtcal::io
