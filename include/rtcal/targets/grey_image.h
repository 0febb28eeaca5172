#pragma once

/// \file
/// A grey-value image as the targets module reads, renders and measures it, without OpenCV in the
/// interface: row-major floats, 0 black … 1 the format's full scale.

#include <filesystem>
#include <vector>

#include "rtcal/export.h"

namespace rtcal::targets {

/// Row-major grey values, `values[v * width_px + u]` for column u, row v (pixel frame of
/// rtcal/camera/conventions.h: (0, 0) is the centre of the top-left pixel). Values are relative
/// to the file format's full scale (255 for 8-bit, 65535 for 16-bit files), so that 0 is black
/// and 1 saturated; rendering may produce values slightly outside [0, 1] before quantisation.
struct GreyImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> values;

  GreyImage() = default;
  GreyImage(int width, int height, float fill = 0.0f)
      : width_px(width),
        height_px(height),
        values(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill) {}
  float& at(int u, int v) { return values[static_cast<std::size_t>(v) * width_px + u]; }
  float at(int u, int v) const { return values[static_cast<std::size_t>(v) * width_px + u]; }
  bool empty() const { return values.empty(); }
};

/// Reads an image file with OpenCV (PNG, TIFF, JPEG, PGM, … whatever imgcodecs reads) at its
/// own bit depth: 8- and 16-bit unsigned and 32-bit float, grey or colour. Colour is reduced to
/// luminance (ITU-R BT.601 weights, OpenCV's `COLOR_BGR2GRAY`). Throws `InputError` naming the
/// file when it is missing, not an image OpenCV can decode, or of another pixel type.
RTCAL_EXPORT GreyImage ReadGreyImage(const std::filesystem::path& path);

/// Writes `image` as an 8- or 16-bit grey file (`bit_depth` 8 or 16; the format from the
/// extension, e.g. .png or .tif), values clamped to [0, 1] and rounded to the nearest level.
/// Written atomically. Throws `InvalidArgumentError` for another bit depth or an empty image,
/// `InputError` when OpenCV cannot encode or the file cannot be written.
RTCAL_EXPORT void WriteGreyImage(const std::filesystem::path& path, const GreyImage& image,
                                 int bit_depth = 8);

}  // namespace rtcal::targets
