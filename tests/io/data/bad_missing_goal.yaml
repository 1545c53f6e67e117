format_version: 1
name: tiny
map:
  bounds: {x_min_m: 0, x_max_m: 10000, y_min_m: 0, y_max_m: 10000}
  resolution_m: 100
  peaks:
    - {name: hill, x_m: 5000, y_m: 5000, height_m: 800, x_decay_m: 1000, y_decay_m: 1000}
vehicle:
  ceiling: {reference: above_datum, value_m: 1500}
start: {x_m: 1000, y_m: 1000, z_m: 100}
