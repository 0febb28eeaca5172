# A small Wild P-30 stereo pair over a 40-ft dish, for end-to-end tests: three target rings and
# the centre, a random 3 mm surface, the 1959 datum (rim heights, centre, azimuth, chaining
# pins), 3 % blunders of 20–50 sigma. Only their y-parallax part is detectable in a stereo pair.
rtcal_scenario: 1
name: small plate pair
seed: 7
reflector:
  focal_length: {value: 18, unit: ft}
  diameter: {value: 40, unit: ft}
  deviations: {kind: random, rms: {value: 3, unit: mm}}
targets:
  kind: rings
  rings:
    - {radius: {value: 1.5, unit: m}, count: 6}
    - {radius: {value: 3.5, unit: m}, count: 10}
    - {radius: {value: 6.0, unit: m}, count: 12}
  centre_target: C
cameras:
  - {id: p30, calibration: ../../../calib/cameras/wild-p30.yaml}
stations:
  kind: stereo_normal
  camera: p30
  base: {value: 7, unit: m}
  distance: {value: 25.5, unit: m}
noise:
  image_sigma: {value: 0.008, unit: mm}
  fiducial_sigma: {value: 0.002, unit: mm}
  plate_placement: {shift: {value: 5, unit: mm}, rotation_deg: 1}
  plate_deformation: {scale_difference: 2.0e-5, shear: 1.0e-5}
control:
  rim_levelling: {points: auto, sigma: {value: 1, unit: mm}}
  centre: C
  azimuth: {point: R3-01, axis: y, approximate: {value: 0.1, unit: m}}   # R3-01 lies on +x
  chaining_pins: {from: R3-04, to: R3-10, sigma: {value: 1, unit: mm}}
  check_distances:
    - {from: C, to: R3-01, sigma: {value: 1, unit: mm}}
adjustment:
  data_snooping: {alpha: 0.001}
blunders: {fraction: 0.03, size_sigmas: [20, 50]}
