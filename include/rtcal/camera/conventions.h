#pragma once

/// \file
/// The frames, signs and units every part of rtcal uses for cameras. Written here once; the other
/// headers refer to it instead of restating it.
///
/// ## Object (world) frames
/// Right-handed, metres. A left-handed input frame (the Wild A-7 Autograph's machine axes) or one
/// in other units (feet, model-scale millimetres) is converted when it is read, at the io boundary,
/// and the reader says so; nothing inside the library ever sees a left-handed frame.
///
/// ## Camera frame
/// Right-handed, metres, origin at the projection centre (the lens' perspective centre):
///   - z along the optical axis, pointing *into the scene* (points in front have z > 0),
///   - x to the right and y downward, as seen looking through the camera at the scene.
///
/// This is the computer-vision orientation of the camera axes (OpenCV, COLMAP). The classical
/// photogrammetric camera frame (x right, y up, z towards the back of the camera) is this frame
/// rotated by 180° about x; in it the collinearity equations carry the familiar minus sign,
/// x = x0 − c·X/Z, which in this frame becomes x = x0 + c·X/Z.
///
/// ## Rotations and poses: world → camera
/// A pose is `cam_from_world`: the rigid motion that maps a point in the world frame into the
/// camera frame, point_in_cam = R_cam_from_world · point_in_world + t_cam_from_world. The rotation
/// matrix's rows are the camera axes expressed in the world frame; the projection centre in world
/// coordinates is −Rᵀ·t. Every module uses this direction; the inverse is always named
/// `world_from_cam`.
///
/// ## Image frame (the model's image coordinates)
/// The plane z = c of the camera frame, seen as the positive (diapositive): metres, x to the right,
/// y downward, parallel to the camera frame's x and y. Its origin is
///   - for plate (film) cameras, the origin of the calibrated fiducial coordinates (usually the
///     fiducial centre); the principal point (x0, y0) is given in it,
///   - for digital cameras, the centre of the sensor, i.e. of the pixel array.
/// The principal distance c is always positive. Distortion coefficients are stated for image
/// coordinates in metres (K1 in m⁻², …; see collinearity_model.h); files state them per their own
/// length unit and are converted when read.
///
/// ## Measurement frames
///   - Digital cameras: pixel coordinates (u, v), u to the right (columns), v downward (rows), in
///     pixels, with integer values at pixel *centres* and (0, 0) at the centre of the top-left
///     pixel (OpenCV's convention). See digital_sensor.h.
///   - Plate cameras: comparator coordinates, in metres inside the library (files and comparators
///     give millimetres), in a frame of the same handedness as the image frame (a comparator that
///     reads y upward is flipped when read). Interior orientation maps them into the image frame.
///     See interior_orientation.h.
