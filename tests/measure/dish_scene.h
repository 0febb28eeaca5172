#pragma once

// A synthetic dish survey for the automatic measurement (no images): a paraboloid with a regular
// grid of dots and rings of coded targets, convergent cameras above it, and what each camera's
// detectors would report — coded points, tag outlines, dots with noise, a few missing, clutter
// (random blobs, blobs inside the tags' quads, twins of dots that make an image's match
// ambiguous) — with the truth of every detection.

#include <random>
#include <vector>

#include "rtcal/measure/automatic_measurement.h"

namespace rtcal::measure::testing {

struct DishSceneOptions {
  double diameter_m = 12.0;
  double focal_length_m = 4.8;
  double dot_pitch_m = 0.24;  // a regular grid: about 1,950 dots on 12 m
  int cameras = 44;
  double noise_px = 0.03;
  double missing = 0.03;  // fraction of the visible dots each image misses
  int clutter = 30;       // random blobs per image
  int twins = 5;          // per image: a second blob 0.4 px from a dot (ambiguous there)
  int blobs_per_tag = 4;  // white cells found as dots inside each detected tag
  int known_coded = 8;    // coded targets with known coordinates
  std::vector<int> few_coded_images = {5, 17, 30};  // they keep three coded targets
  /// > 0: the dots are circles of this diameter, and each detection is the centre of the
  /// circle's image ellipse (targets::EccentricityOffsetPx added), as a real detector's.
  double dot_diameter_m = 0.0;
  unsigned seed = 7;
};

struct DishScene {
  std::vector<MeasureImage> images;
  std::vector<targets::KnownPoint> known;
  std::vector<Eigen::Vector3d> dots_in_world;
  std::vector<Eigen::Vector3d> tags_in_world;  ///< Centre of tag i (point "T{i}").
  std::vector<Rigid3d> cam_from_world;
  /// Per image and detection: the true dot, or −1 for clutter.
  std::vector<std::vector<int>> truth;
  /// Per image and detection of a dot: the image of the dot's centre without noise.
  std::vector<std::vector<Eigen::Vector2d>> centre_px;
  /// The dots' unit normals (towards the cameras).
  std::vector<Eigen::Vector3d> normals;
};

DishScene MakeDishScene(const DishSceneOptions& options = {});

}  // namespace rtcal::measure::testing
