# Mission exports and the GeoTIFF map (issue 5): GDAL reads the files back.
uavplan_add_test(uavplan_export_tests
  export_kml_geojson_csv_test.cpp
  export_local_geodetic_frame_test.cpp
  export_qgc_wpl_test.cpp
  geotiff_map_export_test.cpp)
target_link_libraries(uavplan_export_tests PRIVATE GDAL::GDAL)

# Scenario loader, trajectory CSV, atomic writer (issue 2) and airspace files.
uavplan_add_test(uavplan_io_tests
  airspace_file_test.cpp
  atomic_file_test.cpp
  scenario_loader_test.cpp
  scenario_with_events_test.cpp
  trajectory_csv_test.cpp)

# Real ground (issue 9): elevation rasters through GDAL, geographic scenarios, airspace.
uavplan_add_test(uavplan_real_ground_tests
  elevation_raster_test.cpp
  elevation_resampling_test.cpp
  geographic_scenario_test.cpp)
target_link_libraries(uavplan_real_ground_tests PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES})

# A city of 10^5 buildings written at run time (issue 30 item 5); 10^4 under the sanitizers.
uavplan_add_test(uavplan_large_scenario_tests large_scenario_test.cpp)
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_large_scenario_tests PRIVATE UAVPLAN_SANITIZED=1)
endif()
