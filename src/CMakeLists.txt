# The modules of rtcal, bottom-up: a module may depend only on modules above it in this file
# (rtcal_module refuses any other), so the graph has no cycles. docs/architecture.md gives the
# same table with what each module owns and why it leans on what it does. Sources are paths in
# src/<DIR>/, public headers in include/rtcal/<DIR>/.

set(RTCAL_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
include(GenerateExportHeader)
file(REMOVE_RECURSE "${RTCAL_STAGE_DIR}")  # headers deleted since the last configure go too

# --- Foundation ------------------------------------------------------------------------------
rtcal_module(core
  SOURCES atomic_file.cc dependency_logging.cc error.cc geometry.cc huge_pages.cc
          option_check.cc output_directory.cc parallel.cc progress.cc
          statistics.cc units.cc version.cc
  LIBS glog::glog
  PUBLIC_LIBS Eigen3::Eigen)
# export.h and version_config.h are generated; every module sees them through core.
target_include_directories(rtcal_mod_core PUBLIC "$<BUILD_INTERFACE:${RTCAL_GENERATED_INCLUDE_DIR}>")
generate_export_header(rtcal_mod_core
  BASE_NAME RTCAL
  EXPORT_FILE_NAME "${RTCAL_GENERATED_INCLUDE_DIR}/rtcal/export.h")
configure_file("${PROJECT_SOURCE_DIR}/cmake/version_config.h.in"
               "${RTCAL_GENERATED_INCLUDE_DIR}/rtcal/version_config.h" @ONLY)

# io, the toolkit: the files every module reads and writes — YAML fields (the one reader of
# yaml-cpp), tables, point lists, BAL problems, COLMAP text models.
rtcal_module(io
  HEADERS bal_file.h colmap_text.h handedness.h json_arrays.h ply.h points_file.h text_table.h
          yaml_field.h yaml_writer.h
          rig_file.h
  SOURCES bal_file.cc colmap_text.cc ply.cc points_file.cc text_table.cc yaml_field.cc
          yaml_writer.cc
          rig_file.cc
  DEPENDS core
  LIBS yaml-cpp BZip2::BZip2)

# report, the toolkit: the document model (→ Markdown, HTML), SVG, charts, atomic writing.
rtcal_module(report
  HEADERS document.h plot.h svg.h
  SOURCES document.cc plot.cc svg.cc
  DEPENDS core)

# --- Models and instruments ----------------------------------------------------------------------
rtcal_module(camera
  SOURCES camera_calibration.cc collinearity_model.cc digital_sensor.cc interior_orientation.cc
          omega_phi_kappa.cc opencv_intrinsics.cc
  DEPENDS io)
# io, the camera files of other programs (OpenCV's FileStorage, Agisoft Metashape's XML): made of
# camera's types, with OpenCV's core and tinyxml2 private to it, so that neither the toolkit nor
# librtcal_range links them.
rtcal_module(camera_formats DIR io
  HEADERS camera_formats.h
  SOURCES camera_formats.cc metashape_calibration.cc opencv_calibration.cc
  DEPENDS camera
  LIBS opencv_core tinyxml2::tinyxml2)
rtcal_module(geo
  SOURCES geodetic.cc site_frame.cc
  DEPENDS core
  LIBS PkgConfig::GeographicLib)
# capture: the trigger protocol over an abstract transport and the exposure log; the libusb
# transport is a module of its own so that nothing else links libusb.
rtcal_module(capture
  HEADERS exposure_log.h exposure_sequence.h exposure_trigger.h relay_board.h relay_protocol.h
          trigger_calibration.h usb_transport.h
  SOURCES exposure_log.cc exposure_sequence.cc exposure_trigger.cc file_io.cc relay_board.cc
          relay_protocol.cc trigger_calibration.cc usb_transport.cc
  DEPENDS core)
rtcal_module(capture_libusb DIR capture
  HEADERS libusb_transport.h
  SOURCES libusb_transport.cc
  DEPENDS capture
  LIBS PkgConfig::libusb)

# image_codecs: image files in and out through OpenCV's imgcodecs, opened on first use from the
# plug-in librtcal_image_codecs.so (below): its 140 shared libraries (GDAL, GDCM, poppler, HDF5…)
# stay out of every process that reads no photograph and draws no PNG.
rtcal_module(image_codecs
  SOURCES image_codecs.cc
  DEPENDS core
  LIBS opencv_core ${CMAKE_DL_LIBS})

# --- Computation ---------------------------------------------------------------------------------
rtcal_module(surface
  SOURCES analysis.cc data_snooping.cc elevation_series.cc error_map.cc feed.cc iso_lines.cc
          box_grid.cc panel_index.cc panels.cc paper_quadric.cc paraboloid.cc quadric.cc quadric_fit.cc least_squares.cc
          surface_analysis.cc surface_error_map.cc thin_plate_spline.cc
  DEPENDS core
  LIBS Ceres::ceres)
# orient: the Ceres and OpenCV code sits in the four solver translation units; least_squares.h
# is their private shared part.
rtcal_module(orient
  SOURCES absolute_orientation.cc intersection.cc network_initialisation.cc
          relative_orientation.cc resection.cc
  DEPENDS camera
  LIBS Ceres::ceres opencv_core opencv_calib3d)
# adjust: cost_functions.h is header-only so that the tests can check its analytic Jacobians
# against automatic differentiation.
rtcal_module(adjust
  SOURCES block_kernels.cc bundle_adjustment.cc datum.cc dense_cholesky.cc levenberg_marquardt.cc
          normal_equations.cc problem_builder.cc reduced_inverse.cc
  DEPENDS camera
  LIBS Ceres::ceres)
# io, BAL problems as rtcal networks, solved by rtcal's adjustment (the BAL text format itself is
# the toolkit's): made of adjust's types.
rtcal_module(bal DIR io
  HEADERS bal_network.h
  SOURCES bal_network.cc
  DEPENDS adjust)
# targets: apriltag and OpenCV stay private: no public header of this module includes them.
# The calibration boards (calibration_board.cc) bring calib3d (the chessboard detector) and the
# contrib aruco module (ChArUco).
rtcal_module(targets
  SOURCES grey_image.cc image_targets.cc tag_detector.cc tag_family.cc tag_renderer.cc
          target_field.cc
          dot_eccentricity.cc
          dot_detector.cc
          dot_renderer.cc
          calibration_board.cc
  DEPENDS camera image_codecs
  LIBS apriltag::apriltag opencv_core opencv_imgproc opencv_calib3d opencv_aruco)

# measure: automatic measurement of coded and uncoded targets (orientation by the coded ones,
# the dots matched across the images); OpenCV's calib3d for P3P's candidate poses.
rtcal_module(measure
  SOURCES automatic_measurement.cc
          eccentricity_correction.cc
  DEPENDS orient targets
  LIBS opencv_core opencv_calib3d)

# --- The main job ----------------------------------------------------------------------------------
# io, the formats of the main job (project files, surface jobs and results, BAL problems as
# networks): they are made of the upper modules' types, so they sit above them.
rtcal_module(io_formats DIR io
  HEADERS colmap_project.h elevation_series_file.h panel_layout.h project.h
          surface_fields.h surface_job.h surface_results.h
  SOURCES colmap_project.cc elevation_series_file.cc panel_json.cc panel_layout.cc
          project.cc project_tables.cc surface_fields.cc surface_job.cc surface_results.cc
  DEPENDS geo surface adjust targets
  LIBS nlohmann_json::nlohmann_json)
rtcal_module(pipeline
  SOURCES run_elevation_series.cc run_project.cc
  DEPENDS io_formats orient adjust surface targets
          measure)
# report, the pictures that need OpenCV (the error map's PNG) and the documents of the main job.
rtcal_module(report_figures DIR report
  HEADERS error_map_figure.h
  SOURCES error_map_figure.cc
  DEPENDS report surface image_codecs io
  LIBS opencv_core opencv_imgproc)
rtcal_module(report_surface DIR report
  HEADERS panel_files.h surface_report.h
  SOURCES panel_files.cc panel_section.cc surface_report.cc
  DEPENDS report_figures io_formats)
rtcal_module(report_project DIR report
  HEADERS project_report.h
  SOURCES exports.cc project_document.cc project_report.cc residual_plot.cc results_json.cc
  DEPENDS report_surface pipeline
  LIBS nlohmann_json::nlohmann_json)

# report, the elevation series' report (its JSON, CSV, plots and document).
rtcal_module(report_elevation DIR report
  HEADERS elevation_report.h
  SOURCES elevation_report.cc
  DEPENDS report io_formats
  LIBS nlohmann_json::nlohmann_json)

# --- Applications of the engine ------------------------------------------------------------------
# calibrate: cameras and rigs from photographs of a calibration board (targets' boards, adjust's
# self-calibration, camera_formats' OpenCV files, io's rig files, report's document).
rtcal_module(calibrate
  SOURCES board_calibration.cc calibration_report.cc rig_adjustment.cc
  DEPENDS targets adjust camera_formats report
  LIBS Ceres::ceres opencv_core opencv_calib3d)
rtcal_module(sim
  SOURCES scenario.cc simulate.cc truth_json.cc write_simulated_project.cc
  DEPENDS io_formats surface
  LIBS nlohmann_json::nlohmann_json)
rtcal_module(study
  SOURCES accuracy_studies.cc monte_carlo.cc study_report.cc
  DEPENDS sim pipeline report)
rtcal_module(deflection
  SOURCES congruence.cc deflection_analysis.cc deflection_report.cc epoch_set.cc
          free_network.cc wing_scenario.cc wing_simulation.cc
  DEPENDS capture sim pipeline report)
rtcal_module(range
  SOURCES evaluation.cc intersect.cc range_file.cc range_report.cc range_run.cc
          range_scenario_file.cc range_session.cc range_simulation.cc smoother.cc
          station_model.cc
  DEPENDS camera geo orient capture report)

rtcal_check_headers_claimed()

# --- The libraries ---------------------------------------------------------------------------------
# librtcal_adjust: the bundle adjustment and what it stands on (core, io's toolkit, camera, adjust,
# BAL problems), with Ceres, yaml-cpp and glog, and no OpenCV, apriltag or libusb: the base the
# other libraries link (shared, so that a program has one copy of the error types and the thread
# pool), the component of programs that only adjust bundles (target rtcal::adjust), and all that
# `rtcal_ba bal` loads.
rtcal_shared_library(rtcal_adjust adjust MODULES bal)
# librtcal: every other module, on librtcal_adjust.
rtcal_shared_library(rtcal rtcal MODULES ALL BASE rtcal_adjust)
# The image-codecs plug-in, built and installed beside librtcal, which opens it by that path.
add_library(rtcal_image_codecs MODULE image_codecs/plugin.cc)
target_include_directories(rtcal_image_codecs PRIVATE "${RTCAL_STAGE_DIR}/private/image_codecs")
target_link_libraries(rtcal_image_codecs PRIVATE opencv_core opencv_imgcodecs)
rtcal_target_warnings(rtcal_image_codecs)
add_dependencies(rtcal rtcal_image_codecs)
# librtcal_range, the component range-instrumentation software links: triangulation, stations,
# range files, and the bundle adjustment for orienting its cameras, without libusb, apriltag or
# OpenCV's image codecs (find_package(rtcal COMPONENTS range), target rtcal::range). A program
# links either it or rtcal::rtcal, not both.
rtcal_shared_library(rtcal_range range MODULES range adjust BASE rtcal_adjust)
