// Links the installed rtcal and exercises what a linking program relies on: the version, errors
// thrown inside the shared library caught by their exact type here, and the progress callbacks.
#include <cmath>
#include <cstring>
#include <iostream>

#include <rtcal/camera/collinearity_model.h>
#include <rtcal/core/error.h>
#include <rtcal/core/progress.h>
#include <rtcal/core/units.h>
#include <rtcal/core/version.h>

int main() {
  int failures = 0;
  auto check = [&failures](bool ok, const char* what) {
    if (!ok) {
      std::cerr << "consumer check failed: " << what << '\n';
      ++failures;
    }
  };

  check(std::strcmp(rtcal::VersionString(), EXPECTED_VERSION) == 0, "library version");
  check(std::strcmp(rtcal::VersionString(), RTCAL_VERSION_STRING) == 0, "header version");

  // Thrown inside librtcal, caught here by its own type: the type_info must be exported.
  bool caught = false;
  try {
    rtcal::ParseLengthUnit("furlong", "design.units");
  } catch (const rtcal::InvalidArgumentError& e) {
    caught = std::strstr(e.what(), "design.units") != nullptr &&
             e.kind() == rtcal::ErrorKind::kInvalidArgument;
  }
  check(caught, "InvalidArgumentError crosses the library boundary");

  rtcal::Reporter reporter;
  int progress_calls = 0;
  reporter.OnProgress([&](const rtcal::Progress&) {
    ++progress_calls;
    return rtcal::ProgressAction::kContinue;
  });
  reporter.Report({"consumer", 1, 1, ""});
  check(progress_calls == 1, "progress callback");

  // The camera module: exported code and header templates, its errors across the boundary.
  const auto camera = rtcal::camera::CollinearityModel::Ideal(0.165);
  const auto image = camera.ImageFromCam(Eigen::Vector3d(0.1, 0.2, 10.0));
  check(image && std::abs(image->x() - 0.00165) < 1e-15, "camera projection");
  check(camera.CamFromImage(*image).ok(), "camera image to ray");
  bool camera_caught = false;
  try {
    rtcal::camera::CollinearityModel::Ideal(-0.165);
  } catch (const rtcal::InvalidArgumentError&) {
    camera_caught = true;
  }
  check(camera_caught, "camera InvalidArgumentError crosses the library boundary");

  if (failures == 0) std::cout << "rtcal consumer: all checks passed\n";
  return failures == 0 ? 0 : 1;
}
