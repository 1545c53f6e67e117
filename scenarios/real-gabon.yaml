# Real ground: 40 km x 40 km of the Crystal Mountains foothills in interior Gabon, from the
# SRTM3 tile N00E010 (NASA/USGS, public domain), with the project's own airspace file and a
# pop-up threat. docs/real-terrain.md explains every field and how to make your own.
#
# The ceiling (650 m AMSL) is below the plateau (600-900 m), so with the 40 m clearance and
# the 5 m tracking tolerance the route cannot cross it: it follows the western lowland north
# and turns east through the valley at about 15 km north to reach the goal in the northern
# valley. A restricted area over the lowland (data/gabon-airspace.geojson; a second zone in
# that file lies outside the map and is skipped with a note) pushes it off the direct line,
# and a radar sensed on the way makes DE repair the route in flight.
format_version: 1
name: real-gabon
description: >-
  SRTM3 terrain of interior Gabon (0.35-0.74 N, 10.07-10.48 E), 40 km x 40 km at 90 m cells,
  ceiling 650 m AMSL below the plateau, a restricted area from a GeoJSON file and a pop-up
  radar sensed in flight.
seed: 3
# The centre of the area; altitude 0 makes the local z an altitude above mean sea level
# (EGM96), as SRTM heights are.
geo_origin: {latitude_deg: 0.545, longitude_deg: 10.275, altitude_m: 0}

map:
  bounds: {x_min_m: -20000, x_max_m: 20000, y_min_m: -20000, y_max_m: 20000}
  resolution_m: 90
  elevation:
    # A crop of N00E010.hgt (gdal_translate -projwin 10.07 0.75 10.48 0.34, DEFLATE); see
    # scenarios/data/README.md.
    file: data/gabon-crystal-mountains-srtm3.tif
    resampling: conservative
    voids: refuse
  airspace:
    - file: data/gabon-airspace.geojson

vehicle:
  speed_mps: 50
  min_leg_length_m: 1000
  max_range_factor: 1.6
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  ceiling: {reference: above_datum, value_m: 650}
  sensor_range_m: 5000

# In the western lowland, and in the northern valley 80 m above its floor.
start: {latitude_deg: 0.545, longitude_deg: 10.131, altitude_m: 250, altitude_reference: amsl}
goal: {latitude_deg: 0.6897, longitude_deg: 10.2436, altitude_m: 80, altitude_reference: agl}

events:
  - name: pop-up radar
    appear_time_s: 0
    detection: sensor
    threat: {name: pop-up radar, latitude_deg: 0.640, longitude_deg: 10.137, alpha: 1500, b: 1, c: 0.6, d: 0.6, n: 1}
