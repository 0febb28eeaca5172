# Installs the libraries, their headers and a relocatable CMake package:
#   find_package(rtcal CONFIG REQUIRED)                   ->  rtcal::rtcal (every module)
#   find_package(rtcal CONFIG REQUIRED COMPONENTS range)  ->  rtcal::range (the range component)
#   find_package(rtcal CONFIG REQUIRED COMPONENTS adjust) ->  rtcal::adjust (the bundle adjustment)
# rtcal::rtcal and rtcal::range stand on rtcal::adjust, which they link.
include(CMakePackageConfigHelpers)

set(RTCAL_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rtcal")

install(TARGETS rtcal_adjust rtcal rtcal_range
  EXPORT rtcalTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# The image-codecs plug-in goes beside librtcal, where librtcal opens it (not a link dependency).
install(TARGETS rtcal_image_codecs LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/rtcal" "${PROJECT_BINARY_DIR}/include/rtcal"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
  FILES_MATCHING PATTERN "*.h")
install(TARGETS rtcal_ba rtcal_capture RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# rtcal_ba's commands but bal, opened by rtcal_ba from there.
install(TARGETS rtcal_ba_commands LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/rtcal")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/calib/"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/rtcal/calib")

install(EXPORT rtcalTargets
  NAMESPACE rtcal::
  DESTINATION "${RTCAL_INSTALL_CMAKEDIR}")

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/rtcalConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/rtcalConfig.cmake"
  INSTALL_DESTINATION "${RTCAL_INSTALL_CMAKEDIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/rtcalConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)  # 0.x: every minor release may change the API
install(FILES
  "${PROJECT_BINARY_DIR}/rtcalConfig.cmake"
  "${PROJECT_BINARY_DIR}/rtcalConfigVersion.cmake"
  DESTINATION "${RTCAL_INSTALL_CMAKEDIR}")
