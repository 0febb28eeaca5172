#pragma once

/// \file
/// Opt-in interop with OpenCV's pinhole camera model (`cv::projectPoints`, `cv::undistortPoints`,
/// `cv::calibrateCamera`): the camera matrix and the distortion coefficients (k1, k2, p1, p2, k3).
///
/// This is the only rtcal header that includes OpenCV; a program that includes it links OpenCV's
/// core module itself (`find_package(OpenCV COMPONENTS core)`). The conversions are computed by
/// the library on plain numbers (rtcal/camera/opencv_intrinsics.h), so librtcal itself does not
/// link OpenCV; the `cv::Mat` wrappers below are inline.
///
/// ## Correspondence (digital cameras; frames in rtcal/camera/conventions.h)
/// OpenCV applies distortion to normalised coordinates X/Z, Y/Z and maps to pixels with
/// u = fx·x″ + cx, v = fy·y″ + cy (pixel centres at integers, as in `DigitalSensor`). With pitch
/// (p_x, p_y) and sensor centre (u_c, v_c) = ((W − 1)/2, (H − 1)/2):
///
///     fx = (1 + B1)·c / p_x    fy = c / p_y    cx = u_c + x0 / p_x    cy = v_c + y0 / p_y
///     k1 = K1·c²   k2 = K2·c⁴   k3 = K3·c⁶   p1 = P2·c   p2 = P1·c   (P1 and P2 swap names)
///
/// The models coincide exactly except for the shear B2, which OpenCV's projection lacks (it
/// ignores the camera matrix's skew entry): `ToOpenCv` throws for B2 ≠ 0, `FromOpenCv` for a
/// non-zero skew or distortion terms beyond k3 (k4 … τ). Converting back needs the pixel pitch of
/// the sensor, because OpenCV's fx and fy mix c with it; c is taken from fy.

#include <sstream>
#include <string>

#include <opencv2/core.hpp>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/camera/opencv_intrinsics.h"
#include "rtcal/core/error.h"

namespace rtcal::camera {

/// The two `cv::Mat`s OpenCV's functions take.
struct OpenCvCamera {
  cv::Mat camera_matrix;  ///< 3×3 CV_64F: [fx 0 cx; 0 fy cy; 0 0 1].
  cv::Mat dist_coeffs;    ///< 1×5 CV_64F: k1, k2, p1, p2, k3.
};

/// `OpenCvIntrinsicsFrom` as `cv::Mat`s.
inline OpenCvCamera ToOpenCv(const CollinearityModel& model, const DigitalSensor& sensor) {
  const OpenCvIntrinsics in = OpenCvIntrinsicsFrom(model, sensor);
  OpenCvCamera camera;
  camera.camera_matrix = (cv::Mat_<double>(3, 3) << in.fx_px, 0.0, in.cx_px,  //
                          0.0, in.fy_px, in.cy_px,                            //
                          0.0, 0.0, 1.0);
  camera.dist_coeffs = cv::Mat(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) camera.dist_coeffs.at<double>(0, i) = in.dist_coeffs[i];
  return camera;
}

/// The model equal to an OpenCV camera matrix and distortion vector (4, 5 or more coefficients of
/// type CV_64F or CV_32F; those beyond k3 must be zero). Throws `InvalidArgumentError` for a
/// matrix that is not 3×3 [fx 0 cx; 0 fy cy; 0 0 1], for a non-zero skew, for terms beyond k3.
inline CollinearityModel FromOpenCv(const cv::Mat& camera_matrix, const cv::Mat& dist_coeffs,
                                    const DigitalSensor& sensor) {
  cv::Mat k;
  cv::Mat d;
  if (camera_matrix.rows != 3 || camera_matrix.cols != 3 || camera_matrix.channels() != 1) {
    throw InvalidArgumentError("camera_matrix", "3x3 single-channel",
                               std::to_string(camera_matrix.rows) + "x" +
                                   std::to_string(camera_matrix.cols) + " with " +
                                   std::to_string(camera_matrix.channels()) + " channel(s)");
  }
  camera_matrix.convertTo(k, CV_64F);
  if (k.at<double>(0, 1) != 0.0 || k.at<double>(1, 0) != 0.0 || k.at<double>(2, 0) != 0.0 ||
      k.at<double>(2, 1) != 0.0 || k.at<double>(2, 2) != 1.0) {
    std::ostringstream found;  // the matrix as found, every digit
    found.precision(17);
    for (int i = 0; i < 9; ++i) {
      found << (i == 0 ? "[" : i % 3 == 0 ? "; " : " ") << k.at<double>(i / 3, i % 3);
    }
    throw InvalidArgumentError(
        "camera_matrix", "[fx 0 cx; 0 fy cy; 0 0 1] (rtcal has no counterpart to OpenCV's skew)",
        found.str() + "]");
  }
  OpenCvIntrinsics in;
  in.fx_px = k.at<double>(0, 0);
  in.fy_px = k.at<double>(1, 1);
  in.cx_px = k.at<double>(0, 2);
  in.cy_px = k.at<double>(1, 2);
  if (!dist_coeffs.empty()) {
    dist_coeffs.reshape(1, 1).convertTo(d, CV_64F);
    if (d.cols < 4) {
      throw InvalidArgumentError("dist_coeffs", "4 or more values", std::to_string(d.cols));
    }
    for (int i = 0; i < d.cols; ++i) {
      if (i < 5) {
        in.dist_coeffs[i] = d.at<double>(0, i);
      } else if (d.at<double>(0, i) != 0.0) {
        std::ostringstream found;
        found.precision(17);
        found << d.at<double>(0, i) << " as coefficient " << i + 1
              << " (a rational, thin-prism or tilt term)";
        throw InvalidArgumentError("dist_coeffs",
                                   "zero beyond k3 (rtcal models k1, k2, p1, p2, k3)", found.str());
      }
    }
  }
  return ModelFromOpenCvIntrinsics(in, sensor);
}

}  // namespace rtcal::camera
