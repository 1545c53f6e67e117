# Uses every field of the scenario format once (tests/io/scenario_loader_test.cpp).
format_version: 1
name: every-field
description: a scenario that sets every field
seed: 18446744073709551615
geo_origin: {latitude_deg: -33.5, longitude_deg: 151.25, altitude_m: 12.5}
map:
  bounds: {x_min_m: -2000, x_max_m: 8000, y_min_m: -1000, y_max_m: 4000}
  resolution_m: 50
  horizontal_unit_m: 500
  base_terrain: {a: 0.1, b: 0.2, c: 0.3, d: 0.4, e: 0.5, f: 0.6, g: 0.7, scale_m: 10, offset: 3}
  peaks:
    - {name: knoll, x_m: 6000, y_m: 3000, height_m: 300, x_decay_m: 400, y_decay_m: 600}
    - {x_m: 7000, y_m: 0, height_m: 0, x_decay_m: 1, y_decay_m: 1}
  threats:
    - {name: radar, x_m: 4000, y_m: 1000, alpha: 120, b: 2, c: 0.5, d: 0.25, n: 1.5}
  building_height_reference: above_datum
  buildings:
    - {name: box, x_m: 1000, y_m: 2000, width_m: 100, depth_m: 40, height_m: 75}
    - {name: ell, footprint: [[2000, 2000], [2200, 2000], [2200, 2100], [2100, 2100], [2100, 2300], [2000, 2300], [2000, 2000]], height_m: 60, height_reference: above_datum}
  no_fly_zones:
    - {name: disc, circle: {x_m: 0, y_m: 3000, radius_m: 300}}
    - {name: band, polygon: [[5000, -500], [6000, -500], [6000, 500], [5000, 500]], floor_m: 100, ceiling_m: 400}
events:
  - name: late-threat
    appear_time_s: 30.5
    detection: sensor
    threat: {x_m: 3000, y_m: 1500, alpha: 200, b: 1, c: 1, d: 2, n: 1}
  - name: notam
    detection: broadcast
    no_fly_zone: {circle: {x_m: 5000, y_m: 2500, radius_m: 250}, ceiling_m: 1000}
vehicle:
  speed_mps: 22.5
  min_leg_length_m: 150
  max_range_m: 20000
  min_clearance_m: 25
  max_turn_deg: 45
  max_climb_deg: 20
  ceiling: {reference: above_ground, value_m: 400}
  sensor_range_m: 750
  max_yaw_rate_deg_s: 18
  max_pitch_rate_deg_s: 9
cost: {w_length: 2, w_exposure: 0}
start: {x_m: -1500, y_m: -500, z_m: 120}
goal: {x_m: 7500, y_m: 3500, z_m: 150}
