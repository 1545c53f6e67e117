include(CMakePackageConfigHelpers)

# uavplan (uavplan::uavplan) and every component it links (uavplan::core, uavplan::map, ...).
install(TARGETS uavplan ${uavplan_component_targets} EXPORT uavplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The peers' headers belong to the optional uavplan_peers, which is not installed.
install(DIRECTORY include/uavplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN peers EXCLUDE)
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
