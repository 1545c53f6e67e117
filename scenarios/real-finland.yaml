# Country scale (issue 34): Helsinki-Vantaa airport to Oulu airport, 514 km across southern
# and central Finland, over a 75 km x 540 km corridor of the 9 arc-second Viewfinder
# Panoramas DEM3 mosaic (../shared/data/dem/finland-9s, credit below), with the drone
# restrictions of AIP Finland in the corridor as an airspace file and a pop-up radar on the
# way. docs/real-terrain.md ("Large areas") measures it; docs/scenario-format.md explains
# every field.
#
# Cell size: 30 m, finer than the raster either way (9 arc-seconds: 278 m north-south,
# 117-139 m east-west between 65 and 60 N): 2,501 x 18,001 = 45 million nodes. The map's
# node cap of 2 x 10^7 is gone (issue 34): its
# grids take about 1.1 GB at most (map.memory_budget_mb, default 2048), and what a plan
# touches is less, as the floor and the low ground are built where they are read
# (docs/real-terrain.md, "Large areas"). With the conservative resampling a node takes the
# highest sample within a cell and a pixel of it, so finer cells raise the planning ground
# over the raster less than coarser ones.
#
# The ground is low (0-265 m AMSL in the corridor); the ceiling of 400 m AMSL and the 40 m
# clearance leave the route free over it. Restricted areas (no limits in the file: from the
# ground, unbounded above) are solid; Kilpilahti, east of Helsinki-Vantaa, is on the map,
# the others in the file are beside it and are skipped with notes.
#
# Data credits: DEM3 by Jonathan de Ferranti, http://viewfinderpanoramas.org/dem3.html
# (reduced to 9 arc-seconds by fmidev/smartmet-test-data-gis); restricted areas from AIP
# Finland (ANS Finland) via zanppa/dronemap (GPL-3.0), outdated since 2018-12: test geometry,
# not for flight. scenarios/data/README.md gives the details.
format_version: 1
name: real-finland
description: >-
  Helsinki-Vantaa to Oulu (514 km) over the 9 arc-second DEM of Finland, 75 km x 540 km at
  30 m cells (45 million nodes), ceiling 400 m AMSL, the AIP's restricted areas from a
  GeoJSON file and a pop-up radar sensed in flight.
seed: 3
# Half way between the two airports; altitude 0 makes the local z an altitude above mean sea
# level, as the DEM's heights are.
geo_origin: {latitude_deg: 62.62365, longitude_deg: 25.15895, altitude_m: 0}

map:
  bounds: {x_min_m: -37500, x_max_m: 37500, y_min_m: -270000, y_max_m: 270000}
  resolution_m: 30
  elevation:
    # A lossless crop of the mosaic (24.3-26.0 E, 60.1-65.2 N, 680 x 2,040 samples, 665 KB),
    # made by scenarios/tools/make_real_finland_data.sh; see scenarios/data/README.md.
    file: data/finland-corridor-9s.tif
    resampling: conservative
    voids: refuse
  airspace:
    - file: data/finland-corridor-restricted.geojson

vehicle:
  speed_mps: 50
  min_leg_length_m: 1000
  max_range_factor: 1.6
  min_clearance_m: 40
  max_turn_deg: 60
  max_climb_deg: 30
  ceiling: {reference: above_datum, value_m: 400}
  sensor_range_m: 5000

# Helsinki-Vantaa (EFHK, 55 m) and Oulu (EFOU, 14 m) airports, 60 m above the planning ground.
start: {latitude_deg: 60.3172, longitude_deg: 24.9633, altitude_m: 60, altitude_reference: agl}
goal: {latitude_deg: 64.9301, longitude_deg: 25.3546, altitude_m: 60, altitude_reference: agl}

events:
  - name: pop-up radar
    appear_time_s: 0
    detection: sensor
    threat: {name: pop-up radar, latitude_deg: 62.0, longitude_deg: 25.11, alpha: 1500, b: 1, c: 0.6, d: 0.6, n: 1}
