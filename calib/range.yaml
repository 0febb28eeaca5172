# The bundled simulated range (docs/range.md): four stations a few km apart on a desert range
# (a made-up site at 32.38° N, 106.48° W, 1,200 m, in the manner of the New Mexico ranges), a
# target on a drag-free ballistic path for 30 s, and a tracking radar with a known bias.
#
# Regenerate the range files (the folder calib/range/) with
#     rtcal_ba range-sim calib/range.yaml --force
# and run the range with
#     rtcal_ba range calib/range/range.yaml --output build/range
#
# Station positions are in the site frame (east, north, up from `site`, metres); the range file
# gives them as the survey would: T1 geodetic, T2 UTM, the cameras by resection from control.
# T1 and C1 expose together (T1's instants are the track's epochs); T2 reads 13 ms later and C2
# at 10 Hz, 25 ms later: their readings are interpolated to the epochs. C1's time tags come from
# an exposure log (rtcal/capture/exposure_log.h).
rtcal_range_scenario: 1
units: {length: m, angle: deg, time: s}
seed: 1
site: {latitude_deg: 32.38, longitude_deg: -106.48, height_m: 1200.0}
target:
  start_m: [-2250.0, 6000.0, 300.0]
  velocity_m_s: [150.0, 0.0, 160.0]
  duration_s: 30.0
  gravity_m_s2: 9.80665
truth_rate_hz: 100
stations:
  - {id: T1, kind: theodolite, position_m: [-2000.0, 0.0, 5.0], position_system: geodetic,
     rate_hz: 20, time_offset_s: 0.0, sigma_arcsec: 2.0, azimuth_zero_sigma_arcsec: 1.0,
     level_sigma_arcsec: 1.0, position_sigma_m: 0.005}
  - {id: T2, kind: theodolite, position_m: [2500.0, -300.0, 12.0], position_system: utm,
     rate_hz: 20, time_offset_s: 0.013, sigma_arcsec: 2.0, azimuth_zero_sigma_arcsec: 1.0,
     level_sigma_arcsec: 1.0, position_sigma_m: 0.005}
  - {id: C1, kind: camera, position_m: [-800.0, 1800.0, 3.0], camera: cameras/fullframe-24mm.yaml,
     image_sigma_px: 0.2, rate_hz: 20, time_offset_s: 0.0, control_points: 10,
     control_distance_m: [300.0, 1200.0], exposure_log: true}
  - {id: C2, kind: camera, position_m: [1200.0, 2400.0, 8.0], camera: cameras/fullframe-24mm.yaml,
     image_sigma_px: 0.2, rate_hz: 10, time_offset_s: 0.025, control_points: 10,
     control_distance_m: [300.0, 1200.0]}
instrument:
  id: radar
  position_m: [300.0, -1200.0, 2.0]
  rate_hz: 10
  time_offset_s: 0.037
  sigma: {azimuth_arcsec: 40.0, elevation_arcsec: 40.0, range_m: 1.5}
  bias: {azimuth_arcsec: 30.0, elevation_arcsec: -20.0, range_m: 2.5}
track: {epoch_station: T1, skip_underdetermined_epochs: true}
smoothing: {model: constant-acceleration, process_noise: 1.0}
