#pragma once

// What the readers of other programs' camera files share (rtcal/io/camera_formats.h): the
// options' checks, the sensor and calibration they make, reading a file's text.

#include <string>

#include "rtcal/camera/camera_calibration.h"
#include "rtcal/camera/collinearity_model.h"
#include "rtcal/camera/digital_sensor.h"
#include "rtcal/core/error.h"
#include "rtcal/io/camera_formats.h"

namespace rtcal::io::detail {

/// Throws `InvalidArgumentError` unless the pitch is finite and > 0 (y: or 0, square pixels) and
/// the f-number finite and ≥ 0: checked before the file is read, so that a bad option is not
/// reported as bad input.
void CheckImportOptions(const CameraImportOptions& options);

/// The pixel array of `width_px` × `height_px` pixels with the options' pitch.
camera::DigitalSensor ImportedSensor(int width_px, int height_px,
                                     const CameraImportOptions& options);

/// A digital camera of `model` on `sensor`, named and described from `options` and `source`
/// (the file), status from `options`. Throws `InputError` at `where` (the field that gives the
/// focal length) when c = f·pitch is outside the 1 mm … 10 m an rtcal-camera file accepts, which
/// is most likely a pixel pitch in the wrong unit.
camera::CameraCalibration ImportedCalibration(const camera::CollinearityModel& model,
                                              const camera::DigitalSensor& sensor,
                                              const CameraImportOptions& options,
                                              const std::string& source, const char* format,
                                              const InputLocation& where);

}  // namespace rtcal::io::detail
