# End-to-end tests of the uavplan program: they run the built binary (cli_runner.hpp).
if(TARGET uavplan_cli)
  function(uavplan_add_cli_test name)
    uavplan_add_test(${name} ${ARGN})
    target_compile_definitions(${name} PRIVATE UAVPLAN_CLI="$<TARGET_FILE:uavplan_cli>")
    add_dependencies(${name} uavplan_cli)
  endfunction()

  uavplan_add_cli_test(uavplan_cli_tests validate_check_cli_test.cpp)        # validate, check
  # The text reports' number format, a header of the program's own.
  uavplan_add_test(uavplan_cli_format_tests fixed_format_test.cpp)
  target_include_directories(uavplan_cli_format_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/uavplan)
  uavplan_add_cli_test(uavplan_cli_run_tests run_compare_cli_test.cpp)       # run, compare
  uavplan_add_cli_test(uavplan_cli_export_tests export_map_cli_test.cpp)     # export, map
  target_link_libraries(uavplan_cli_export_tests PRIVATE GDAL::GDAL)
  uavplan_add_cli_test(uavplan_cli_bench_voxel_tests bench_voxel_cli_test.cpp)  # bench-voxel
  uavplan_add_cli_test(uavplan_cli_plot_tests plot_cli_test.cpp)             # plot
  uavplan_add_cli_test(uavplan_cli_real_ground_tests real_gabon_cli_test.cpp)  # run on real ground
  uavplan_add_cli_test(uavplan_cli_real_finland_tests real_finland_cli_test.cpp)  # country scale, 514 km
  target_link_libraries(uavplan_cli_real_finland_tests PRIVATE GDAL::GDAL)
  uavplan_add_cli_test(uavplan_cli_agl_limits_tests agl_limits_cli_test.cpp)  # limits above real ground
  uavplan_add_cli_test(uavplan_cli_interrupt_tests interrupt_cli_test.cpp)  # signals, exit codes 3/130/143
  uavplan_add_cli_test(uavplan_cli_lazy_gdal_tests lazy_gdal_cli_test.cpp)  # GDAL loaded on first use only
  # The program itself does not link libgdal; the export CLI tests (which link GDAL to read
  # the GeoTIFF back) are the control that the check finds a linked libgdal.
  add_test(NAME uavplan_cli_does_not_link_gdal
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:uavplan_cli>
                   -DCONTROL=$<TARGET_FILE:uavplan_cli_export_tests> -P ${CMAKE_CURRENT_SOURCE_DIR}/no_gdal_at_start_up.cmake)
  if(TARGET uavplan_peers_cli)
    add_test(NAME uavplan_cli_runs_the_peers_beside_it
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:uavplan_cli> -DTWIN=$<TARGET_FILE:uavplan_peers_cli>
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/peers_beside -P ${CMAKE_CURRENT_SOURCE_DIR}/peers_beside_the_program.cmake)
  endif()
  # Issue 30 item 4: every number the README and docs mark is what the program gives now
  # (deterministic runs; the tables' times are not compared). Release only: the sanitized
  # program would take minutes over the grid A* rows for the same answer.
  if(NOT UAVPLAN_SANITIZE)
    find_package(Python3 COMPONENTS Interpreter REQUIRED)
    add_test(NAME DocsNumbers.AgreeWithTheProgram
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/docs_numbers.py --check
                     --uavplan $<TARGET_FILE:uavplan_cli>)
    set_tests_properties(DocsNumbers.AgreeWithTheProgram PROPERTIES TIMEOUT 300)
  endif()
endif()
