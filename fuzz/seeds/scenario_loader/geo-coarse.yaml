# fuzz_scenario_loader seed: scenarios/real-gabon.yaml's geographic start and goal
# (latitude, longitude, AMSL and AGL altitudes) on analytic terrain at 2 km cells, without
# its raster and airspace files (the fuzz target resolves file names in an empty directory,
# so those would refuse every mutation before the map is built).
format_version: 1
name: geo-coarse
seed: 3
geo_origin: {latitude_deg: 0.545, longitude_deg: 10.275, altitude_m: 0}
map:
  bounds: {x_min_m: -20000, x_max_m: 20000, y_min_m: -20000, y_max_m: 20000}
  resolution_m: 2000
  peaks:
    - {name: plateau, x_m: 5000, y_m: 0, height_m: 800, x_decay_m: 8000, y_decay_m: 12000}
  no_fly_zones:
    - {name: lowland, polygon: [[-14000, -6000], [-9000, -6000], [-9000, 2000], [-14000, 2000]], floor_m: 0, ceiling_m: 3000}
vehicle:
  speed_mps: 50
  min_leg_length_m: 1000
  max_range_factor: 1.6
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  ceiling: {reference: above_datum, value_m: 1650}
  sensor_range_m: 5000
start: {latitude_deg: 0.545, longitude_deg: 10.131, altitude_m: 250, altitude_reference: amsl}
goal: {latitude_deg: 0.6897, longitude_deg: 10.2436, altitude_m: 80, altitude_reference: agl}
events:
  - name: pop-up radar
    appear_time_s: 0
    detection: sensor
    threat: {name: pop-up radar, latitude_deg: 0.640, longitude_deg: 10.137, alpha: 1500, b: 1, c: 0.6, d: 0.6, n: 1}
