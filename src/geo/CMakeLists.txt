# geo: WGS84 geodetic, ECEF, UTM/UPS and local east-north-up site frames over GeographicLib,
# which stays out of the public headers.
target_sources(rtcal PRIVATE geodetic.cc site_frame.cc)
target_link_libraries(rtcal PRIVATE PkgConfig::GeographicLib)
