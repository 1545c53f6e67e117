# Reports: plans, verdicts, costs and flights as JSON (the run directory's metrics.json and
# events.json, the campaign's report).
uavplan_component(reports
  PUBLIC_COMPONENTS cost planners sim vehicle
  PUBLIC_LIBRARIES nlohmann_json::nlohmann_json
  SOURCES
    report_json.cpp
    simulation_json.cpp
)
# Both instantiate nlohmann-json's templates: one unit compiles them once.
set_source_files_properties(report_json.cpp simulation_json.cpp PROPERTIES UNITY_GROUP json)
