#pragma once

/// \file
/// The pixel array of a digital camera: size, pixel pitch, and the mapping between pixel
/// coordinates and the metric image frame of rtcal/camera/conventions.h.

#include <Eigen/Core>

#include "rtcal/export.h"

namespace rtcal::camera {

/// A rectangular array of `width_px` × `height_px` pixels with pitch `pitch_x_m` × `pitch_y_m`.
///
/// Pixel frame: u to the right (columns), v downward (rows), integer values at pixel centres,
/// (0, 0) at the centre of the top-left pixel (OpenCV's convention; COLMAP puts (0.5, 0.5) there).
/// Image frame: metres, same axis directions, origin at the centre of the array, which is the
/// pixel position ((width_px − 1) / 2, (height_px − 1) / 2):
///
///     x = (u − (width_px − 1)/2) · pitch_x_m,   y = (v − (height_px − 1)/2) · pitch_y_m
///
///     DigitalSensor sensor(8256, 5504, 4.35e-6, 4.35e-6);   // a 45-megapixel full-frame sensor
///     Eigen::Vector2d xy = sensor.ImageFromPixel({0.0, 0.0});  // top-left pixel, metres
class RTCAL_EXPORT DigitalSensor {
 public:
  /// Throws `InvalidArgumentError` unless both sizes are ≥ 1 and both pitches finite and > 0.
  DigitalSensor(int width_px, int height_px, double pitch_x_m, double pitch_y_m);

  int width_px() const noexcept { return width_px_; }
  int height_px() const noexcept { return height_px_; }
  double pitch_x_m() const noexcept { return pitch_x_m_; }
  double pitch_y_m() const noexcept { return pitch_y_m_; }
  /// The mean of the two pitches: how a sigma given in pixels becomes one in metres (the image
  /// frame's) when the pixels are not quite square.
  double mean_pitch_m() const noexcept { return 0.5 * (pitch_x_m_ + pitch_y_m_); }
  /// Physical size of the array (outer edges of the edge pixels), metres.
  double width_m() const noexcept { return width_px_ * pitch_x_m_; }
  double height_m() const noexcept { return height_px_ * pitch_y_m_; }
  /// Pixel position of the image-frame origin, ((width_px − 1)/2, (height_px − 1)/2).
  Eigen::Vector2d centre_px() const { return {0.5 * (width_px_ - 1), 0.5 * (height_px_ - 1)}; }

  /// Pixel → image frame (metres), templated for `ceres::Jet`.
  template <typename T>
  void ImageFromPixel(const T* pixel, T* point_in_image) const {
    point_in_image[0] = (pixel[0] - T(0.5 * (width_px_ - 1))) * T(pitch_x_m_);
    point_in_image[1] = (pixel[1] - T(0.5 * (height_px_ - 1))) * T(pitch_y_m_);
  }
  /// Image frame (metres) → pixel, templated for `ceres::Jet`.
  template <typename T>
  void PixelFromImage(const T* point_in_image, T* pixel) const {
    pixel[0] = point_in_image[0] / T(pitch_x_m_) + T(0.5 * (width_px_ - 1));
    pixel[1] = point_in_image[1] / T(pitch_y_m_) + T(0.5 * (height_px_ - 1));
  }

  Eigen::Vector2d ImageFromPixel(const Eigen::Vector2d& pixel) const {
    Eigen::Vector2d point_in_image;
    ImageFromPixel(pixel.data(), point_in_image.data());
    return point_in_image;
  }
  Eigen::Vector2d PixelFromImage(const Eigen::Vector2d& point_in_image) const {
    Eigen::Vector2d pixel;
    PixelFromImage(point_in_image.data(), pixel.data());
    return pixel;
  }

 private:
  int width_px_;
  int height_px_;
  double pitch_x_m_;
  double pitch_y_m_;
};

}  // namespace rtcal::camera
