# A small, fast scene for the end-to-end `uavplan run` test: flat ground, a straight
# corridor 12 km long, and a pop-up threat on the straight line, detected in flight.
format_version: 1
name: small-pop-up
description: Flat 14 km x 8 km area; a sensor-detected pop-up threat cuts the direct line.
seed: 7
map:
  bounds: {x_min_m: 0, x_max_m: 14000, y_min_m: -4000, y_max_m: 4000}
  resolution_m: 100
  horizontal_unit_m: 1000
events:
  - name: pop-up
    appear_time_s: 0
    detection: sensor
    threat: {name: pop-up, x_m: 8000, y_m: 0, alpha: 2000, b: 1, c: 1, d: 1, n: 2}
vehicle:
  speed_mps: 50
  min_leg_length_m: 1000
  max_range_factor: 1.5
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  sensor_range_m: 4000
  max_yaw_rate_deg_s: 12
  max_pitch_rate_deg_s: 10
cost:
  w_length: 1
  w_exposure: 3
start: {x_m: 1000, y_m: 0, z_m: 300}
goal: {x_m: 13000, y_m: 0, z_m: 300}
