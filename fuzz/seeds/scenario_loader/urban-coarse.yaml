# fuzz_scenario_loader seed: a 1 km x 600 m corner of scenarios/paper-urban.yaml at 20 m
# cells (1,581 nodes instead of 150,801), with a few of its blocks and towers and one
# footprint building, so that building the map of an accepted mutation stays cheap.
format_version: 1
name: urban-coarse
seed: 2
geo_origin: {latitude_deg: 50.100, longitude_deg: 8.650, altitude_m: 100}
map:
  bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 600}
  resolution_m: 20
  horizontal_unit_m: 100
  buildings:
    - {name: block-00-00, x_m: 100, y_m: 100, width_m: 120, depth_m: 120, height_m: 130}
    - {name: block-01-00, x_m: 300, y_m: 100, width_m: 120, depth_m: 120, height_m: 24}
    - {name: tower-02-00, x_m: 500, y_m: 100, width_m: 200, depth_m: 200, height_m: 300}
    - {name: block-03-01, x_m: 700, y_m: 300, width_m: 120, depth_m: 120, height_m: 18}
    - {name: tower-04-02, x_m: 900, y_m: 500, width_m: 120, depth_m: 120, height_m: 220}
    - {name: ell, footprint: [[40, 440], [160, 440], [160, 500], [100, 500], [100, 560], [40, 560]], height_m: 110}
events:
  - name: new-no-fly-zone
    appear_time_s: 150
    detection: broadcast
    no_fly_zone:
      name: new-no-fly-zone
      circle: {x_m: 600, y_m: 500, radius_m: 70}
vehicle:
  speed_mps: 15
  min_leg_length_m: 100
  max_range_factor: 1.5
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  ceiling: {reference: above_datum, value_m: 200}
  sensor_range_m: 400
  max_yaw_rate_deg_s: 30
  max_pitch_rate_deg_s: 20
cost: {w_length: 1, w_exposure: 3}
start: {x_m: 200, y_m: 200, z_m: 60}
goal: {x_m: 800, y_m: 400, z_m: 100}
