# fuzz_scenario_loader seed: scenarios/paper-mountain.yaml at 1 km cells (1,581 nodes
# instead of 150,801), comments dropped, so that building the map of an accepted mutation
# stays cheap.
format_version: 1
name: paper-mountain
description: >-
  Paper scene 1: seven peaks on a rolling base terrain, 50 km x 30 km, ceiling 1000 m
  above the datum; two static threats and a pop-up threat near (32 km, 15 km) that is
  detected in flight by the on-board sensor.
seed: 1
geo_origin:
  latitude_deg: 61.10
  longitude_deg: 6.80
  altitude_m: 0

map:
  bounds: {x_min_m: 0, x_max_m: 50000, y_min_m: 0, y_max_m: 30000}
  resolution_m: 1000
  horizontal_unit_m: 1000
  # Eq. 8 with SPEC §9's coefficients, then z1_m = 120 x (z1 + 2.5).
  base_terrain: {a: 1.0, b: 0.3, c: 0.6, d: 0.2, e: 0.4, f: 0.5, g: 0.35, scale_m: 120, offset: 2.5}
  # Eq. 9: (x_i, y_i, h_i, x_si, y_si) of SPEC §9, km converted to metres.
  peaks:
    - {name: P1, x_m: 10000, y_m: 8000, height_m: 1900, x_decay_m: 4000, y_decay_m: 4000}
    - {name: P2, x_m: 18000, y_m: 16000, height_m: 2300, x_decay_m: 5000, y_decay_m: 3500}
    - {name: P3, x_m: 26000, y_m: 9000, height_m: 2100, x_decay_m: 4500, y_decay_m: 5000}
    - {name: P4, x_m: 28000, y_m: 22000, height_m: 1800, x_decay_m: 4000, y_decay_m: 4000}
    - {name: P5, x_m: 15000, y_m: 25000, height_m: 1600, x_decay_m: 5000, y_decay_m: 4000}
    - {name: P6, x_m: 36000, y_m: 13000, height_m: 1700, x_decay_m: 3500, y_decay_m: 4500}
    - {name: P7, x_m: 22000, y_m: 4000, height_m: 1500, x_decay_m: 4000, y_decay_m: 3000}
  # Eq. 10, dx and dy in km: f = alpha / (b + c dx^2 + d dy^2)^n metres.
  threats:
    - {name: radar-west, x_m: 12500, y_m: 14500, alpha: 700, b: 1, c: 0.5, d: 0.5, n: 1}
    - {name: sam-gap, x_m: 21500, y_m: 12500, alpha: 700, b: 1, c: 0.5, d: 0.5, n: 1}

events:
  - name: pop-up-threat
    appear_time_s: 0
    detection: sensor
    threat: {name: pop-up-threat, x_m: 32000, y_m: 15000, alpha: 2400, b: 1, c: 0.3, d: 0.3, n: 1}

vehicle:
  speed_mps: 60
  min_leg_length_m: 1000
  max_range_factor: 1.5
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  ceiling: {reference: above_datum, value_m: 1000}
  sensor_range_m: 6000
  max_yaw_rate_deg_s: 15
  max_pitch_rate_deg_s: 10

cost:
  w_length: 1
  w_exposure: 3

start: {x_m: 2000, y_m: 2000, z_m: 600}
goal: {x_m: 35000, y_m: 20000, z_m: 900}
