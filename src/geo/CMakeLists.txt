# Geodesy and GIS: the local geodetic frame (GeographicLib), GDAL opened on first use, the
# elevation rasters, the airspace files and the GeoTIFF map.
uavplan_component(geo
  PUBLIC_COMPONENTS core map
  PRIVATE_COMPONENTS scenario
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json $<BUILD_INTERFACE:uavplan_gdal_headers> ${GeographicLib_LIBRARIES}
                    ${CMAKE_DL_LIBS}
  SOURCES
    airspace_file.cpp
    elevation_raster.cpp
    gdal_library.cpp
    geotiff_map_export.cpp
    local_geodetic_frame.cpp
)

# The soname of the GDAL found at configure time, the name gdal_library.cpp opens at run
# time: the dynamic loader then finds it as it would a linked library.
# CMake's FindGDAL sets GDAL_LIBRARY; GDAL's own package config sets the imported location.
set(uavplan_gdal_file ${GDAL_LIBRARY})
foreach(property IMPORTED_LOCATION IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_NONE)
  if(NOT uavplan_gdal_file)
    get_target_property(uavplan_gdal_file GDAL::GDAL ${property})
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${uavplan_gdal_file}
                OUTPUT_VARIABLE uavplan_gdal_headers RESULT_VARIABLE uavplan_objdump_result)
if(NOT uavplan_objdump_result EQUAL 0 OR NOT uavplan_gdal_headers MATCHES "SONAME +([^ \n]+)")
  message(FATAL_ERROR "cannot read the soname of GDAL's library '${uavplan_gdal_file}' with "
                      "'${CMAKE_OBJDUMP} -p' (binutils)")
endif()
set(UAVPLAN_GDAL_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "soname of libgdal, opened on first use")
# Without the components' precompiled header, which was built without this definition.
set_source_files_properties(gdal_library.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "UAVPLAN_GDAL_SONAME=\"${UAVPLAN_GDAL_SONAME}\"")
