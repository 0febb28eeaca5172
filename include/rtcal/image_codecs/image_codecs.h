#pragma once

/// \file
/// Image files in and out — OpenCV's imgcodecs, loaded on first use.
///
/// Debian's libopencv_imgcodecs brings 140 shared libraries with it (GDAL, GDCM, poppler, HDF5
/// among them): linked into librtcal, every process paid for loading them — 0.25 s and 54 MiB
/// before `main` — though only reading photographs and writing the error map's PNG use them. They
/// now live in a plug-in, `librtcal_image_codecs.so` beside librtcal, which these functions open
/// the first time they are called; a project or BAL run without photographs never loads it.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rtcal/export.h"

namespace rtcal::image_codecs {

/// cv::imdecode of `bytes` with `flags` into `image`: false, with OpenCV's message in `error`,
/// where OpenCV threw; an image it does not recognise comes back empty, as from cv::imdecode.
/// Throws `InternalError` naming the plug-in when it cannot be loaded.
RTCAL_EXPORT bool Decode(const std::vector<char>& bytes, int flags, cv::Mat* image,
                         std::string* error);

/// cv::imencode of `image` as `extension` (".png", ".tif", …) into `bytes`: false, with the
/// reason in `error`, where OpenCV could not. Throws `InternalError` when the plug-in cannot be
/// loaded.
RTCAL_EXPORT bool Encode(const std::string& extension, const cv::Mat& image,
                         std::vector<unsigned char>* bytes, std::string* error);

}  // namespace rtcal::image_codecs
