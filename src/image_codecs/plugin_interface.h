#pragma once

// The plug-in's two entry points (private header shared by the plug-in and its loader). C names,
// so that dlsym finds them; both sides link the same OpenCV core, so its types cross as they are.

#include <cstddef>
#include <vector>

namespace cv {
class Mat;
}

extern "C" {
// 1 on success; 0 with a NUL-terminated message in error[0 … error_size) where OpenCV threw.
using RtcalImageDecode = int (*)(const char* data, std::size_t size, int flags, cv::Mat* image,
                                 char* error, std::size_t error_size);
using RtcalImageEncode = int (*)(const char* extension, const cv::Mat* image,
                                 std::vector<unsigned char>* bytes, char* error,
                                 std::size_t error_size);
}

namespace rtcal::image_codecs::internal {
constexpr const char* kPluginFile = "librtcal_image_codecs.so";
constexpr const char* kDecodeSymbol = "rtcal_image_decode";
constexpr const char* kEncodeSymbol = "rtcal_image_encode";
}  // namespace rtcal::image_codecs::internal
