#include "rtcal/io/bal_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>
#include <bzlib.h>
#include <fmt/compile.h>
#include <fmt/format.h>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"
#include "rtcal/core/rigid.h"
#include "rtcal/io/text_table.h"

namespace rtcal::io {
namespace {

constexpr const char* kCameraFieldNames[9] = {"rx", "ry", "rz", "tx", "ty", "tz", "f", "k1", "k2"};
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

bool IsBzip2(const std::string& bytes) { return bytes.compare(0, 3, "BZh") == 0; }

// Points `stream` at `data` from `at` on, as much of it as libbz2's unsigned counter holds.
void Feed(bz_stream& stream, std::string_view data, std::size_t at) {
  // bzlib's interface is not const-correct; it never writes through next_in.
  stream.next_in = const_cast<char*>(data.data() + at);
  stream.avail_in = static_cast<unsigned>(
      std::min<std::size_t>(data.size() - at, std::numeric_limits<unsigned>::max()));
}

// Decompresses every concatenated bzip2 stream of `compressed` (what `bzip2 -c a b` writes).
std::string Bunzip2(const std::string& compressed, const std::string& name) {
  std::string text;
  std::array<char, 1 << 16> chunk;
  std::size_t consumed = 0;
  while (consumed < compressed.size()) {
    bz_stream stream;
    std::memset(&stream, 0, sizeof(stream));
    if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) {
      throw InputError("cannot start bzip2 decompression (out of memory)", {name, 0, 0, ""});
    }
    Feed(stream, compressed, consumed);
    int status = BZ_OK;
    while (status == BZ_OK) {
      stream.next_out = chunk.data();
      stream.avail_out = static_cast<unsigned>(chunk.size());
      const unsigned in_before = stream.avail_in;
      status = BZ2_bzDecompress(&stream);
      text.append(chunk.data(), chunk.size() - stream.avail_out);
      consumed += in_before - stream.avail_in;
      if (status == BZ_OK && stream.avail_in == 0 && stream.avail_out != 0) {
        if (consumed < compressed.size()) {
          Feed(stream, compressed, consumed);
          continue;
        }
        BZ2_bzDecompressEnd(&stream);
        throw InputError(
            fmt::format("bzip2 data is truncated (ends after {} bytes)", compressed.size()),
            {name, 0, 0, ""});
      }
    }
    BZ2_bzDecompressEnd(&stream);
    if (status != BZ_STREAM_END) {
      throw InputError(
          fmt::format("bzip2 data is corrupt near byte {} (libbz2 error {})", consumed, status),
          {name, 0, 0, ""});
    }
    // Another stream may follow; anything else after the last one is garbage.
    if (consumed < compressed.size() && !IsBzip2(compressed.substr(consumed, 3))) {
      throw InputError(
          fmt::format("{} bytes after the end of the bzip2 data", compressed.size() - consumed),
          {name, 0, 0, ""});
    }
  }
  return text;
}

// A field of the file by its parts ("observations", 3, "x"), named in full only for an error:
// formatting a name for each of a million values cost more than reading them.
struct Field {
  const char* group;
  int index = -1;  // < 0: `group` is the whole name
  const char* member = nullptr;

  std::string Name() const {
    if (index < 0) return group;
    return member == nullptr ? fmt::format("{}[{}]", group, index)
                             : fmt::format("{}[{}].{}", group, index, member);
  }
};

// Splits the text into white-space separated tokens, keeping track of line and column.
class Scanner {
 public:
  Scanner(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  // The next token; throws when the text ends first, saying what was expected.
  std::string_view Next(const Field& field) {
    SkipSpace();
    if (pos_ >= text_.size()) {
      throw InputError(fmt::format("file ends early, expected {}", field.Name()),
                       Here(field.Name()));
    }
    token_line_ = line_;
    token_column_ = static_cast<int>(pos_ - line_start_) + 1;
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  double NextDouble(const Field& field) {
    const std::string_view token = Next(field);
    const std::optional<double> value = ParseNumber(token);
    if (!value) {
      throw InputError(fmt::format("'{}' is not a finite number", token),
                       TokenLocation(field.Name()));
    }
    return *value;
  }

  // An integer in [minimum, maximum].
  int NextInt(const Field& field, long long minimum, long long maximum) {
    std::string_view token = Next(field);
    long long value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error == std::errc::result_out_of_range ||
        (error == std::errc() && end == token.data() + token.size() &&
         (value < minimum || value > maximum))) {
      throw InputError(
          fmt::format("{} must be in [{}, {}], got {}", field.Name(), minimum, maximum, token),
          TokenLocation(field.Name()));
    }
    if (error != std::errc() || end != token.data() + token.size()) {
      throw InputError(fmt::format("'{}' is not an integer", token), TokenLocation(field.Name()));
    }
    return static_cast<int>(value);
  }

  void ExpectEnd() {
    SkipSpace();
    if (pos_ < text_.size()) {
      const std::string_view rest = Next({""});
      throw InputError(fmt::format("unexpected '{}' after the last point",
                                   rest.substr(0, std::min<std::size_t>(rest.size(), 32))),
                       TokenLocation(""));
    }
  }

  // A location for an error about the value just read.
  InputLocation TokenLocation(const std::string& field) const {
    return {name_, token_line_, token_column_, field};
  }

 private:
  static bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
      ++pos_;
    }
  }
  InputLocation Here(const std::string& field) const {
    return {name_, line_, static_cast<int>(pos_ - line_start_) + 1, field};
  }

  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
  int token_line_ = 0;
  int token_column_ = 0;
};

// A reservation no larger than what `text` could hold (each value takes at least two characters),
// so that a corrupt count cannot make the reader allocate gigabytes before it fails.
std::size_t SafeReserve(long long count, std::size_t values_each, std::size_t text_size) {
  return static_cast<std::size_t>(
      std::min<long long>(count, static_cast<long long>(text_size / (2 * values_each) + 1)));
}

// Throws InvalidArgumentError unless `value`, the problem's `field`, is finite: the reader
// refuses anything else, so the writer must not write it.
void RequireFinite(double value, const Field& field) {
  if (!std::isfinite(value)) {
    throw InvalidArgumentError(fmt::format("BAL problem {}", field.Name()), "a finite number",
                               fmt::format("{}", value));
  }
}

// Throws InvalidArgumentError for a problem that `ReadBalProblem` could not read back.
void RequireReadable(const BalProblem& problem) {
  if (problem.cameras.empty() || problem.points.empty() || problem.observations.empty()) {
    throw InvalidArgumentError(
        "BAL problem", "at least one camera, point and observation (the format's counts are ≥ 1)",
        fmt::format("{} cameras, {} points, {} observations", problem.cameras.size(),
                    problem.points.size(), problem.observations.size()));
  }
  CheckBalIndices(problem);
  const auto each = [](const auto& items, int size, const char* group, const char* const* members,
                       const auto& value) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (int k = 0; k < size; ++k) {
        RequireFinite(value(items[i], k), {group, static_cast<int>(i), members[k]});
      }
    }
  };
  each(problem.observations, 2, "observations", kAxisNames,
       [](const BalObservation& o, int k) { return o.xy_px[k]; });
  each(problem.cameras, 9, "cameras", kCameraFieldNames,
       [](const BalCamera& camera, int k) { return camera[static_cast<std::size_t>(k)]; });
  each(problem.points, 3, "points", kAxisNames,
       [](const Eigen::Vector3d& point, int k) { return point[k]; });
}

// The file's text, laid out as the published problems are; numbers as FormatNumber writes them
// (fmt's shortest round trip), formatted into one buffer.
std::string BalText(const BalProblem& problem) {
  // Compiled format strings: parsing "{} {} {} {}" at run time cost more than formatting the
  // numbers (a tenth of a large problem's whole solve). The output is the same.
  fmt::memory_buffer text;
  const auto out = std::back_inserter(text);
  fmt::format_to(out, FMT_COMPILE("{} {} {}\n"), problem.cameras.size(), problem.points.size(),
                 problem.observations.size());
  for (const BalObservation& observation : problem.observations) {
    fmt::format_to(out, FMT_COMPILE("{} {} {} {}\n"), observation.camera_index,
                   observation.point_index, observation.xy_px.x(), observation.xy_px.y());
  }
  for (const BalCamera& camera : problem.cameras) {
    for (const double value : camera) fmt::format_to(out, FMT_COMPILE("{}\n"), value);
  }
  for (const Eigen::Vector3d& point : problem.points) {
    for (int k = 0; k < 3; ++k) fmt::format_to(out, FMT_COMPILE("{}\n"), point[k]);
  }
  return fmt::to_string(text);
}

// `text` as one bzip2 stream (block size 900 k, bzip2's default), fed to libbz2 in pieces so
// that a text beyond 4 GiB (its counters are unsigned int) compresses too.
std::string Bzip2(std::string_view text, const std::string& name) {
  bz_stream stream;
  std::memset(&stream, 0, sizeof(stream));
  if (BZ2_bzCompressInit(&stream, 9, 0, 0) != BZ_OK) {
    throw OutputError("cannot start bzip2 compression (out of memory)", name);
  }
  std::string compressed;
  std::array<char, 1 << 16> chunk;
  std::size_t fed = 0;
  int status = BZ_RUN_OK;
  while (status != BZ_STREAM_END) {
    if (stream.avail_in == 0 && fed < text.size()) {
      Feed(stream, text, fed);
      fed += stream.avail_in;
    }
    stream.next_out = chunk.data();
    stream.avail_out = static_cast<unsigned>(chunk.size());
    status =
        BZ2_bzCompress(&stream, stream.avail_in == 0 && fed == text.size() ? BZ_FINISH : BZ_RUN);
    if (status != BZ_RUN_OK && status != BZ_FINISH_OK && status != BZ_STREAM_END) {
      BZ2_bzCompressEnd(&stream);
      throw OutputError(fmt::format("bzip2 compression failed (libbz2 error {})", status), name);
    }
    compressed.append(chunk.data(), chunk.size() - stream.avail_out);
  }
  BZ2_bzCompressEnd(&stream);
  return compressed;
}

}  // namespace

Eigen::Quaterniond BalRotation(const BalCamera& camera) {
  return RotationFromVector({camera[kBalRx], camera[kBalRy], camera[kBalRz]});
}

void CheckBalIndices(const BalProblem& problem) {
  const auto num_cameras = static_cast<int>(problem.cameras.size());
  const auto num_points = static_cast<int>(problem.points.size());
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const BalObservation& observation = problem.observations[i];
    if (observation.camera_index < 0 || observation.camera_index >= num_cameras ||
        observation.point_index < 0 || observation.point_index >= num_points) {
      throw InvalidArgumentError(
          fmt::format("BAL observation {}", i),
          fmt::format("camera index < {} and point index < {}", num_cameras, num_points),
          fmt::format("camera {}, point {}", observation.camera_index, observation.point_index));
    }
  }
}

BalProblem ReadBalProblem(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::string text = ReadRegularFile(path, "BAL file");
  if (IsBzip2(text)) text = Bunzip2(text, name);
  Scanner scanner(text, name);

  const int num_cameras = scanner.NextInt({"camera count"}, 1, INT_MAX);
  const int num_points = scanner.NextInt({"point count"}, 1, INT_MAX);
  const int num_observations = scanner.NextInt({"observation count"}, 1, INT_MAX);

  BalProblem problem;
  problem.observations.reserve(SafeReserve(num_observations, 4, text.size()));
  for (int i = 0; i < num_observations; ++i) {
    BalObservation observation;
    observation.camera_index = scanner.NextInt({"observations", i, "camera"}, 0, num_cameras - 1);
    observation.point_index = scanner.NextInt({"observations", i, "point"}, 0, num_points - 1);
    observation.xy_px.x() = scanner.NextDouble({"observations", i, "x"});
    observation.xy_px.y() = scanner.NextDouble({"observations", i, "y"});
    problem.observations.push_back(observation);
  }
  problem.cameras.reserve(SafeReserve(num_cameras, 9, text.size()));
  for (int i = 0; i < num_cameras; ++i) {
    BalCamera camera;
    for (int k = 0; k < 9; ++k) {
      camera[k] = scanner.NextDouble({"cameras", i, kCameraFieldNames[k]});
    }
    problem.cameras.push_back(camera);
  }
  problem.points.reserve(SafeReserve(num_points, 3, text.size()));
  for (int i = 0; i < num_points; ++i) {
    Eigen::Vector3d point;
    for (int k = 0; k < 3; ++k) point[k] = scanner.NextDouble({"points", i, kAxisNames[k]});
    problem.points.push_back(point);
  }
  scanner.ExpectEnd();
  return problem;
}

void WriteBalProblem(const BalProblem& problem, const std::filesystem::path& path) {
  RequireReadable(problem);
  const std::string text = BalText(problem);
  WriteFileAtomically(path, path.extension() == ".bz2" ? Bzip2(text, path.string()) : text);
}

namespace {

// BAL's P = R·X + t and projection, with R (`rotation`, BalRotation(camera)) given: a caller
// projecting many points forms each camera's once.
Eigen::Vector3d PointInCamera(const BalCamera& camera, const Eigen::Quaterniond& rotation,
                              const Eigen::Vector3d& point_in_world) {
  return rotation * point_in_world +
         Eigen::Vector3d(camera[kBalTx], camera[kBalTy], camera[kBalTz]);
}

Eigen::Vector2d Project(const BalCamera& camera, const Eigen::Quaterniond& rotation,
                        const Eigen::Vector3d& point_in_world) {
  const Eigen::Vector3d p_cam = PointInCamera(camera, rotation, point_in_world);
  const Eigen::Vector2d p = -p_cam.head<2>() / p_cam.z();
  const double r2 = p.squaredNorm();
  return camera[kBalF] * (1.0 + r2 * (camera[kBalK1] + r2 * camera[kBalK2])) * p;
}

}  // namespace

Eigen::Vector3d BalPointInCamera(const BalCamera& camera, const Eigen::Vector3d& point_in_world) {
  return PointInCamera(camera, BalRotation(camera), point_in_world);
}

Eigen::Vector2d BalProject(const BalCamera& camera, const Eigen::Vector3d& point_in_world) {
  return Project(camera, BalRotation(camera), point_in_world);
}

namespace {

// ½·Σ‖residual‖² over the observations `index(0 … count − 1)` in that order, each camera's
// rotation formed once (the same bits as BalProject).
template <typename Index>
double SumOfSquares(const BalProblem& problem, std::size_t count, const Index& index) {
  CheckBalIndices(problem);
  std::vector<Eigen::Quaterniond> rotations;
  rotations.reserve(problem.cameras.size());
  for (const BalCamera& camera : problem.cameras) rotations.push_back(BalRotation(camera));
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const BalObservation& observation = problem.observations[index(i)];
    const auto c = static_cast<std::size_t>(observation.camera_index);
    const Eigen::Vector2d predicted =
        Project(problem.cameras[c], rotations[c],
                problem.points[static_cast<std::size_t>(observation.point_index)]);
    sum += (predicted - observation.xy_px).squaredNorm();
  }
  return 0.5 * sum;
}

}  // namespace

double BalCost(const BalProblem& problem) {
  return SumOfSquares(problem, problem.observations.size(), [](std::size_t i) { return i; });
}

double BalCost(const BalProblem& problem, const std::vector<int>& observations) {
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (observations[i] < 0 || observations[i] >= static_cast<int>(problem.observations.size())) {
      throw InvalidArgumentError(
          fmt::format("BAL observation list [{}]", i),
          fmt::format("an index < {}, the problem's observations", problem.observations.size()),
          fmt::format("{}", observations[i]));
    }
  }
  return SumOfSquares(problem, observations.size(),
                      [&](std::size_t i) { return static_cast<std::size_t>(observations[i]); });
}

}  // namespace rtcal::io
