target_sources(uavplan PRIVATE
  atomic_file.cpp
  report_json.cpp
  trajectory_csv.cpp)
