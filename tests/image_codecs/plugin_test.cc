// The image codecs come from the plug-in, opened on first use: until then the process has not
// loaded OpenCV's imgcodecs (and its GDAL, poppler, …). This test links librtcal and OpenCV's
// core only.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_ flags only: nothing of it is linked

#include "rtcal/image_codecs/image_codecs.h"

namespace rtcal::image_codecs {
namespace {

bool Loaded(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  std::stringstream text;
  text << maps.rdbuf();
  return text.str().find(library) != std::string::npos;
}

TEST(ImageCodecs, LoadsOpenCVsCodecsOnlyWhenFirstUsed) {
  ASSERT_TRUE(std::ifstream("/proc/self/maps").good()) << "needs Linux's /proc";
  EXPECT_FALSE(Loaded("libopencv_imgcodecs")) << "linked in: every process would load it";
  cv::Mat image(3, 4, CV_16U);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) image.at<std::uint16_t>(r, c) = 1000 * r + 7 * c;
  }
  std::vector<unsigned char> png;
  std::string error;
  ASSERT_TRUE(Encode(".png", image, &png, &error)) << error;
  EXPECT_TRUE(Loaded("librtcal_image_codecs.so"));
  EXPECT_TRUE(Loaded("libopencv_imgcodecs"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
  cv::Mat back;
  ASSERT_TRUE(
      Decode(std::vector<char>(png.begin(), png.end()), cv::IMREAD_UNCHANGED, &back, &error))
      << error;
  ASSERT_EQ(back.type(), CV_16U);
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST(ImageCodecs, ReportsWhatOpenCVCannotDo) {
  std::string error;
  cv::Mat decoded;
  // Not an image: decoded empty, as cv::imdecode does.
  EXPECT_TRUE(Decode(std::vector<char>{'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'},
                     cv::IMREAD_UNCHANGED, &decoded, &error));
  EXPECT_TRUE(decoded.empty());
  std::vector<unsigned char> bytes;
  EXPECT_FALSE(Encode(".no-such-format", cv::Mat::zeros(2, 2, CV_8U), &bytes, &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace rtcal::image_codecs
