# 10 km x 10 km of flat ground with one tall building and one no-fly zone (CLI tests).
format_version: 1
name: flat-box
map:
  bounds: {x_min_m: 0, x_max_m: 10000, y_min_m: 0, y_max_m: 10000}
  resolution_m: 100
  buildings:
    - {name: tower, x_m: 5000, y_m: 5000, width_m: 400, depth_m: 400, height_m: 300}
  no_fly_zones:
    - {name: restricted, circle: {x_m: 5000, y_m: 8000, radius_m: 500}}
vehicle:
  min_leg_length_m: 1000
  max_range_factor: 1.5
  ceiling: {reference: above_datum, value_m: 500}
start: {x_m: 1000, y_m: 1000, z_m: 100}
goal: {x_m: 9000, y_m: 1000, z_m: 100}
