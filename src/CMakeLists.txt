# The one library target. Each module folder adds its sources with target_sources(rtcal PRIVATE …)
# and links what it needs; headers live under include/rtcal/<module>/.
add_library(rtcal SHARED)  # shared: one copy of the error types for every program linking it
add_library(rtcal::rtcal ALIAS rtcal)
set_target_properties(rtcal PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME rtcal)
rtcal_target_warnings(rtcal)

set(RTCAL_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
include(GenerateExportHeader)
generate_export_header(rtcal
  BASE_NAME RTCAL
  EXPORT_FILE_NAME "${RTCAL_GENERATED_INCLUDE_DIR}/rtcal/export.h")
configure_file("${PROJECT_SOURCE_DIR}/cmake/version_config.h.in"
               "${RTCAL_GENERATED_INCLUDE_DIR}/rtcal/version_config.h" @ONLY)

target_include_directories(rtcal
  PUBLIC
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
    "$<BUILD_INTERFACE:${RTCAL_GENERATED_INCLUDE_DIR}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(rtcal PUBLIC cxx_std_17)

# Public dependencies: their types appear in rtcal's headers.
target_link_libraries(rtcal PUBLIC Eigen3::Eigen)
# Private dependencies: kept out of public headers.
target_link_libraries(rtcal PRIVATE fmt::fmt)

add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(capture)
add_subdirectory(io)
add_subdirectory(surface)
add_subdirectory(geo)
add_subdirectory(orient)
add_subdirectory(adjust)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(sim)
add_subdirectory(targets)
add_subdirectory(study)
add_subdirectory(deflection)
add_subdirectory(range)
