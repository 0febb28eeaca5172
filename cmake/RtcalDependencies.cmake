# Every dependency is found the ordinary way, at the version Debian 12 ships
# (see cmake/setup-debian.sh, which installs them).
find_package(PkgConfig REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(apriltag 3.3 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9.1 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(BZip2 REQUIRED)  # compressed BAL problems (io/bal_file)
find_package(tinyxml2 9 REQUIRED)  # Agisoft Metashape's calibration XML (io/camera_formats)

# GeographicLib 2.1 on Debian ships no CMake config file; libusb and umockdev are pkg-config only.
pkg_check_modules(GeographicLib REQUIRED IMPORTED_TARGET geographiclib>=2.1)
pkg_check_modules(libusb REQUIRED IMPORTED_TARGET libusb-1.0>=1.0.26)

if(RTCAL_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  pkg_check_modules(umockdev REQUIRED IMPORTED_TARGET umockdev-1.0>=0.17)
  find_program(UMOCKDEV_RUN umockdev-run REQUIRED)
endif()
if(RTCAL_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
endif()
