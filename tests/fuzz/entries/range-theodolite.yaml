# Fuzz entry (tests/fuzz/CMakeLists.txt): a range job of one theodolite, whose table is fuzzed.
# Copied as calib/fuzz/.
rtcal_range: 1
units: {length: m, angle: deg, time: s}
frame: east-north-up
site: {latitude_deg: 32.38, longitude_deg: -106.48, height_m: 1200.0}
stations:
  - id: T1
    kind: theodolite
    position: {latitude_deg: 32.3799982276, longitude_deg: -106.5012496506, height_m: 1205.3186}
    position_sigma_m: 0.005
    sigma_azimuth_arcsec: 2
    sigma_elevation_arcsec: 2
    azimuth_zero_sigma_arcsec: 1
    level_sigma_arcsec: 1
    observations: ../range/T1.csv
