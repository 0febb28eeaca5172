rtcal_elevation_series: 1
name: fuzz seed
rigging_elevation: {value: 45, unit: deg}
surveys:
  - {id: low, elevation: {value: 20, unit: deg}, surface: projects/ohio-state-1959/surface.yaml}
  - {id: mid, elevation: {value: 45, unit: deg}, surface: projects/ohio-state-1959/surface.yaml}
  - {id: high, elevation: {value: 80, unit: deg}, surface: projects/ohio-state-1959/surface.yaml}
