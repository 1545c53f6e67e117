include(CMakePackageConfigHelpers)

# uavplan (uavplan::uavplan) and every component it links (uavplan::core, uavplan::map, ...).
install(TARGETS uavplan ${uavplan_component_targets} EXPORT uavplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Only the facade (uavplan/uavplan.hpp) and the headers it reaches are installed: the
# interfaces people implement (GlobalPlanner, LocalReplanner, TerrainSource) and the
# types they and the facade's results are made of. The rest (grid allocators, the search
# core, the planners' and replanners' own options, readers and writers) stays private to
# the build. The set is the facade's #include closure, found here, so it cannot drift.
set(uavplan_public_headers)
set(uavplan_header_queue uavplan/uavplan.hpp)
while(uavplan_header_queue)
  list(POP_FRONT uavplan_header_queue header)
  if(header IN_LIST uavplan_public_headers)
    continue()
  endif()
  list(APPEND uavplan_public_headers ${header})
  file(STRINGS ${PROJECT_SOURCE_DIR}/include/${header} includes REGEX "^#include [<\"]uavplan/")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include [<\"](uavplan/[^>\"]+)[>\"].*" "\\1" included "${line}")
    list(APPEND uavplan_header_queue ${included})
  endforeach()
endwhile()
foreach(header ${uavplan_public_headers})
  get_filename_component(header_dir ${header} DIRECTORY)
  install(FILES include/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_dir})
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/uavplan/uavplan.hpp)
if(UAVPLAN_BUILD_APPS)
  install(TARGETS uavplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # `uavplan bench peers` runs it from beside the program.
  if(TARGET uavplan_peers_cli)
    install(TARGETS uavplan_peers_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
install(EXPORT uavplanTargets NAMESPACE uavplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavplan)
configure_package_config_file(cmake/uavplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uavplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uavplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uavplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uavplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uavplan)
