# End-to-end tests of the uavplan program: they run the built binary (issue 2).
if(TARGET uavplan_cli)
  uavplan_add_test(uavplan_cli_tests
    validate_check_cli_test.cpp)
  target_compile_definitions(uavplan_cli_tests PRIVATE UAVPLAN_CLI="$<TARGET_FILE:uavplan_cli>")
  add_dependencies(uavplan_cli_tests uavplan_cli)
  uavplan_add_test(uavplan_cli_run_tests
    run_compare_cli_test.cpp)
  target_compile_definitions(uavplan_cli_run_tests PRIVATE UAVPLAN_CLI="$<TARGET_FILE:uavplan_cli>")
  add_dependencies(uavplan_cli_run_tests uavplan_cli)
  # export and map commands (issue 5).
  uavplan_add_test(uavplan_cli_export_tests
    export_map_cli_test.cpp)
  target_compile_definitions(uavplan_cli_export_tests PRIVATE UAVPLAN_CLI="$<TARGET_FILE:uavplan_cli>")
  target_link_libraries(uavplan_cli_export_tests PRIVATE GDAL::GDAL)
  add_dependencies(uavplan_cli_export_tests uavplan_cli)
  # bench-voxel command (issue 3, grid A*).
  uavplan_add_test(uavplan_cli_bench_voxel_tests
    bench_voxel_cli_test.cpp)
  target_compile_definitions(uavplan_cli_bench_voxel_tests PRIVATE UAVPLAN_CLI="$<TARGET_FILE:uavplan_cli>")
  add_dependencies(uavplan_cli_bench_voxel_tests uavplan_cli)
endif()
