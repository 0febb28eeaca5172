# A scenario whose reflector diameter has no known unit (line 6): rtcal_ba sim exits 3.
rtcal_scenario: 1
name: bad unit
reflector:
  focal_length: {value: 18, unit: ft}
  diameter: {value: 40, unit: feet}
