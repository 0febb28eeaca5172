#pragma once

/// \file
/// What a bundle adjustment reads: the network of cameras, images, object points and every
/// observation with its a-priori standard error. Frames, signs and units follow
/// rtcal/camera/conventions.h: world frame right-handed metres, poses `cam_from_world`, image
/// coordinates in image-frame metres (after interior orientation for plates; pixels converted with
/// `camera::DigitalSensor::ImageFromPixel`, sigmas with the pixel pitch).
///
/// Theodolite observations assume a local level world frame (x east, y north, z up, as
/// rtcal/geo/site_frame.h produces); over the few hundred metres of a reflector survey the earth's
/// curvature and refraction are below the instruments' resolution and are not modelled.
///
///     Network network;
///     network.cameras.push_back({"p30", model, {Parameter::kC, Parameter::kX0, Parameter::kY0}});
///     network.images.push_back({"left", "p30", left_from_world});
///     network.points.push_back({"P12", approximate_p12});
///     network.image_points.push_back({"left", "P12", {0.0123, -0.0456}, 5e-6});
///     network.control.push_back({"rim1", rim1_in_world, {0.002, 0.002, 0.001}});
///     network.distances.push_back({"pin1", "pin2", 30.4800, 0.0005});

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/rigid.h"

namespace rtcal::adjust {

/// A camera (one set of interior parameters), shared by every image it took.
struct Camera {
  std::string id;
  /// Interior orientation: the fixed values, or the start values of the free ones.
  camera::CollinearityModel model;
  /// The parameters the adjustment estimates (self-calibration); empty: the camera is fixed.
  std::vector<camera::CollinearityModel::Parameter> free_parameters;
};

/// An image: one exterior orientation.
struct Image {
  std::string id;
  std::string camera_id;
  /// Start value (or the known value, when `fixed`) of the pose world → camera.
  Rigid3d cam_from_world;
  /// Hold the exterior orientation at its given value.
  bool fixed = false;
};

/// An object point (target, control, check or theodolite station) with its start value.
struct ObjectPoint {
  std::string id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  ///< Metres.
};

/// "Not observed" for one axis of a control point: that coordinate is free.
inline constexpr double kFreeAxis = std::numeric_limits<double>::infinity();

/// Observed coordinates of an object point: control (foreground control included) or a check
/// point. Per axis the sigma says how the coordinate takes part: 0 holds it fixed, a positive
/// value weights it, `kFreeAxis` leaves it free (height-only control: {kFreeAxis, kFreeAxis, σz}).
struct ControlPoint {
  std::string point_id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  ///< Metres.
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Zero();         ///< Per axis, metres.
  /// A check point: its coordinates are not used by the adjustment, only compared with the
  /// adjusted point afterwards (`AdjustmentResult::check_points`).
  bool check_only = false;
};

/// An image point: the point `point_id` measured in image `image_id`.
struct ImagePointObservation {
  std::string image_id;
  std::string point_id;
  Eigen::Vector2d point_in_image_m = Eigen::Vector2d::Zero();  ///< Image frame, metres.
  double sigma_m = 1e-6;  ///< Standard error of each coordinate (uncorrelated), metres, > 0.
};

/// An image point measured in pixels of a digital camera (rtcal/camera/conventions.h), converted
/// into the image frame; the sigma in pixels becomes metres through the mean pixel pitch.
inline ImagePointObservation ImagePointFromPixels(std::string image_id, std::string point_id,
                                                  const Eigen::Vector2d& pixel, double sigma_px,
                                                  const camera::DigitalSensor& sensor) {
  return {std::move(image_id), std::move(point_id), sensor.ImageFromPixel(pixel),
          sigma_px * 0.5 * (sensor.pitch_x_m() + sensor.pitch_y_m())};
}

/// A measured distance between two object points (scale bar, taped chaining pins).
struct DistanceObservation {
  std::string point_a;
  std::string point_b;
  double distance_m = 0.0;  ///< > 0.
  double sigma_m = 0.0;     ///< > 0.
};

/// A theodolite set up over the object point `point_id` (its trunnion axis centre). The
/// horizontal circle's orientation (the reading that points north, +y) is an unknown of the
/// adjustment, estimated per station.
struct TheodoliteStation {
  std::string id;
  std::string point_id;
  double orientation_start_rad = 0.0;  ///< Start value of the circle orientation.
};

/// A horizontal direction and a zenith angle read at `station_id` to object point `target_id`.
/// Direction: clockwise from the circle's zero, reading = azimuth − orientation, azimuth
/// clockwise from north (+y) towards east (+x). Zenith angle from the upward vertical (+z).
struct TheodoliteObservation {
  std::string station_id;
  std::string target_id;
  double direction_rad = 0.0;
  double zenith_angle_rad = 0.0;
  double sigma_direction_rad = 0.0;  ///< > 0.
  double sigma_zenith_rad = 0.0;     ///< > 0.
};

/// The whole network. Ids are unique within their kind; every reference must resolve.
struct Network {
  std::vector<Camera> cameras;
  std::vector<Image> images;
  std::vector<ObjectPoint> points;
  std::vector<ImagePointObservation> image_points;
  std::vector<ControlPoint> control;
  std::vector<DistanceObservation> distances;
  std::vector<TheodoliteStation> stations;
  std::vector<TheodoliteObservation> theodolite;
};

}  // namespace rtcal::adjust
