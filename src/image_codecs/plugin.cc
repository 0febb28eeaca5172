// librtcal_image_codecs.so: OpenCV's imgcodecs behind two C entry points, loaded by librtcal
// on first use (include/rtcal/image_codecs/image_codecs.h says why).

#include <cstring>
#include <exception>

#include <opencv2/imgcodecs.hpp>

#include "image_codecs/plugin_interface.h"

namespace {

void CopyMessage(const char* message, char* error, std::size_t error_size) {
  if (error_size == 0) return;
  std::strncpy(error, message, error_size - 1);
  error[error_size - 1] = '\0';
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) int rtcal_image_decode(const char* data, std::size_t size,
                                                              int flags, cv::Mat* image,
                                                              char* error, std::size_t error_size) {
  try {
    const cv::Mat bytes(1, static_cast<int>(size), CV_8U, const_cast<char*>(data));
    *image = cv::imdecode(bytes, flags);
    return 1;
  } catch (const std::exception& e) {
    CopyMessage(e.what(), error, error_size);
    return 0;
  }
}

__attribute__((visibility("default"))) int rtcal_image_encode(const char* extension,
                                                              const cv::Mat* image,
                                                              std::vector<unsigned char>* bytes,
                                                              char* error, std::size_t error_size) {
  try {
    if (cv::imencode(extension, *image, *bytes)) return 1;
    CopyMessage("OpenCV has no encoder for this format and pixel type", error, error_size);
    return 0;
  } catch (const std::exception& e) {
    CopyMessage(e.what(), error, error_size);
    return 0;
  }
}

}  // extern "C"
