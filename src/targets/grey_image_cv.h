#pragma once

// GreyImage ↔ cv::Mat (CV_32FC1) for the module's sources.

#include <opencv2/core.hpp>

#include "rtcal/targets/grey_image.h"

namespace rtcal::targets::internal {

// A header over the image's floats, no copy; valid while `image` lives and is not resized.
inline cv::Mat AsMat(const GreyImage& image) {
  return cv::Mat(image.height_px, image.width_px, CV_32FC1,
                 const_cast<float*>(image.values.data()));
}

inline GreyImage FromMat(const cv::Mat& mat) {
  GreyImage image(mat.cols, mat.rows);
  cv::Mat header = AsMat(image);
  mat.convertTo(header, CV_32F);
  return image;
}

}  // namespace rtcal::targets::internal
