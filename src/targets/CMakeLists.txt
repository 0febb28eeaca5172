target_sources(rtcal PRIVATE grey_image.cc tag_detector.cc tag_family.cc tag_renderer.cc
                             target_field.cc image_targets.cc)
# apriltag and OpenCV stay private: no public header of this module includes them.
target_link_libraries(rtcal PRIVATE apriltag::apriltag ${OpenCV_LIBS})
