#include "rtcal/targets/grey_image.h"

#include <fstream>
#include <iterator>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_ flags only
#include <opencv2/imgproc.hpp>

#include "rtcal/core/atomic_file.h"
#include "rtcal/core/error.h"
#include "rtcal/core/input_file.h"
#include "rtcal/image_codecs/image_codecs.h"

#include "targets/grey_image_cv.h"

namespace rtcal::targets {

GreyImage ReadGreyImage(const std::filesystem::path& path) {
  const std::string file = path.string();
  // The bytes are read here and decoded from memory: cv::imread logs to stderr about a file
  // it cannot open, and the library never prints.
  RequireRegularFile(path, "image");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(std::filesystem::exists(path) ? "cannot read the image: cannot open the file"
                                                   : "cannot read the image: no such file",
                     {file, 0, 0, ""});
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  cv::Mat raw;
  std::string error;
  if (!bytes.empty() &&
      !image_codecs::Decode(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, &raw, &error)) {
    throw InputError(fmt::format("cannot decode the image: {}", error), {file, 0, 0, ""});
  }
  if (raw.empty()) {
    throw InputError("cannot read the image: not a format OpenCV decodes (PNG, TIFF, JPEG, PGM, …)",
                     {file, 0, 0, ""});
  }
  if (raw.depth() != CV_8U && raw.depth() != CV_16U && raw.depth() != CV_32F) {
    throw InputError(fmt::format("image pixels must be 8- or 16-bit unsigned or 32-bit float, "
                                 "got OpenCV depth {}",
                                 raw.depth()),
                     {file, 0, 0, ""});
  }
  const double full_scale = raw.depth() == CV_8U ? 255.0 : raw.depth() == CV_16U ? 65535.0 : 1.0;
  if (raw.channels() != 1 && raw.channels() != 3 && raw.channels() != 4) {
    throw InputError(fmt::format("image must have 1, 3 or 4 channels, got {}", raw.channels()),
                     {file, 0, 0, ""});
  }
  cv::Mat grey = raw;
  if (raw.channels() > 1) {
    cv::cvtColor(raw, grey, raw.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  }
  cv::Mat scaled;
  grey.convertTo(scaled, CV_32F, 1.0 / full_scale);
  return internal::FromMat(scaled);
}

void WriteGreyImage(const std::filesystem::path& path, const GreyImage& image, int bit_depth) {
  if (bit_depth != 8 && bit_depth != 16) {
    throw InvalidArgumentError("bit_depth", "8 or 16", std::to_string(bit_depth));
  }
  if (image.empty()) throw InvalidArgumentError("image", "not empty", "an empty image");
  const double full_scale = bit_depth == 8 ? 255.0 : 65535.0;
  cv::Mat out;
  internal::AsMat(image).convertTo(out, bit_depth == 8 ? CV_8U : CV_16U, full_scale);
  std::vector<unsigned char> bytes;
  std::string extension = path.extension().string();
  if (extension.empty()) extension = ".png";
  std::string error;
  if (!image_codecs::Encode(extension, out, &bytes, &error)) {
    throw InputError(
        fmt::format("cannot encode a {}-bit grey image as '{}': {}", bit_depth, extension, error),
        {path.string(), 0, 0, ""});
  }
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace rtcal::targets
