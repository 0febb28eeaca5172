target_sources(rtcal PRIVATE error_map.cc error_map_render.cc iso_lines.cc thin_plate_spline.cc)
target_link_libraries(rtcal PRIVATE ${OpenCV_LIBS})
