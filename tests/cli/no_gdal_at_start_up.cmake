# cmake -DPROGRAM=... -DCONTROL=... -P no_gdal_at_start_up.cmake
# The uavplan program must not depend on libgdal, directly or through another library: GDAL
# and its hundred-odd dependencies would then be mapped at every start-up
# (src/geo/gdal_library.hpp). CONTROL is a test program that links GDAL itself: the same
# check must find libgdal there, so that the check cannot pass by listing nothing.
include(${CMAKE_CURRENT_LIST_DIR}/dependencies_of.cmake)

dependencies_of(${CONTROL} control)
if(NOT control MATCHES "libgdal\\.so")
  message(FATAL_ERROR "the control ${CONTROL} links GDAL, yet ldd lists no libgdal:\n${control}")
endif()
dependencies_of(${PROGRAM} program)
if(program MATCHES "[^\n]*libgdal\\.so[^\n]*")
  message(FATAL_ERROR "${PROGRAM} depends on GDAL at start-up (${CMAKE_MATCH_0}); GDAL must be opened "
                      "on first use through src/geo/gdal_library.hpp, never linked")
endif()
string(REGEX MATCHALL "\n" lines "${program}")
list(LENGTH lines count)
message(STATUS "${PROGRAM}: ${count} shared libraries at start-up, none of them GDAL")
