# The simulated range, written by `rtcal_ba range-sim calib/range.yaml` (seed 1): do not edit, regenerate.
# Schema: docs/range.md. Site frame: east-north-up at `site`, metres, right-handed.
rtcal_range: 1
units: {length: m, angle: deg, time: s}
frame: east-north-up
site: {latitude_deg: 32.3800000000, longitude_deg: -106.4800000000, height_m: 1200.0000}
stations:
  - id: T1
    kind: theodolite
    position: {latitude_deg: 32.3799982276, longitude_deg: -106.5012496506, height_m: 1205.3186}
    position_sigma_m: 0.005
    sigma_azimuth_arcsec: 2
    sigma_elevation_arcsec: 2
    azimuth_zero_sigma_arcsec: 1
    level_sigma_arcsec: 1
    observations: T1.csv
  - id: T2
    kind: theodolite
    position: {utm_zone: 13, hemisphere: north, easting_m: 363273.7808, northing_m: 3583185.7295, height_m: 1212.4966}
    position_sigma_m: 0.005
    sigma_azimuth_arcsec: 2
    sigma_elevation_arcsec: 2
    azimuth_zero_sigma_arcsec: 1
    level_sigma_arcsec: 1
    observations: T2.csv
  - id: C1
    kind: camera
    camera: ../cameras/fullframe-24mm.yaml
    image_sigma_px: 0.2
    control: C1-control.csv
    observations: C1.csv
    exposure_log: C1-exposures.tsv
    exposure_log_origin_ns: -9223372036854775807
  - id: C2
    kind: camera
    camera: ../cameras/fullframe-24mm.yaml
    image_sigma_px: 0.2
    control: C2-control.csv
    observations: C2.csv
instruments:
  - id: radar
    measurement: azimuth-elevation-range
    site: {latitude_deg: 32.3691808022, longitude_deg: -106.4768129278, height_m: 1202.1203}
    sigma_azimuth_arcsec: 40
    sigma_elevation_arcsec: 40
    sigma_range_m: 1.5
    observations: radar.csv
track: {epoch_station: T1, skip_underdetermined_epochs: true}
smoothing: {model: constant-acceleration, process_noise: 1}
truth: truth.csv
# The instrument's true bias (the known answer the evaluation should find): azimuth 30.000", elevation -20.000", range 2.5000 m.
