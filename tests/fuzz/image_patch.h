#pragma once

// How the image fuzzers (tag_detector, dot_detector) edit their rendered picture: input bytes
// 0–2 place a patch (left, top, width; the height follows from the length), bytes 4… are its
// grey values (/255), row by row, clipped at the image border, replacing the picture's or added
// to them (clipped at 1). Byte 3 is the target's own.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "rtcal/targets/grey_image.h"

namespace rtcal::fuzz {

inline void ApplyPatch(const std::uint8_t* data, std::size_t size, bool add,
                       targets::GreyImage* image) {
  if (size < 4) return;
  const int left = data[0] % image->width_px;
  const int top = data[1] % image->height_px;
  const int width = 1 + data[2] % image->width_px;
  for (std::size_t i = 4; i < size; ++i) {
    const int u = left + static_cast<int>((i - 4) % width);
    const int v = top + static_cast<int>((i - 4) / width);
    if (u >= image->width_px || v >= image->height_px) continue;
    const float value = static_cast<float>(data[i]) / 255.0f;
    image->at(u, v) = add ? std::min(1.0f, image->at(u, v) + value) : value;
  }
}

}  // namespace rtcal::fuzz
