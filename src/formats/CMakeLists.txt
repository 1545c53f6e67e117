# File formats in and out: trajectory CSV, QGroundControl .plan, QGC WPL 110, KML, GeoJSON,
# CSV with lat/lon (the mission exports and ExportedMission), Moving AI benchmarks.
uavplan_component(formats
  PUBLIC_COMPONENTS core geo map search
  PRIVATE_COMPONENTS path scenario
  PUBLIC_LIBRARIES nlohmann_json::nlohmann_json
  SOURCES
    exported_mission.cpp
    geodetic_csv_export.cpp
    geojson_export.cpp
    kml_export.cpp
    mission_export.cpp
    moving_ai.cpp
    qgc_plan_export.cpp
    qgc_plan_reader.cpp
    trajectory_csv.cpp
    wpl_export.cpp
    wpl_reader.cpp
)
# The files that read or write JSON compile as one unit: each instantiated nlohmann-json's
# templates on its own (10-20 s per file at -O3, longer under the sanitizers, most of it
# that same code).
set_source_files_properties(qgc_plan_reader.cpp geojson_export.cpp qgc_plan_export.cpp
                            PROPERTIES UNITY_GROUP json)
