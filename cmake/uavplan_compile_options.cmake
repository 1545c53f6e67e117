# Warnings and sanitizers are attached to our own targets through this interface library,
# never forced into CMAKE_CXX_FLAGS, so a consumer's flags stay its own.
add_library(uavplan_compile_options INTERFACE)
target_compile_features(uavplan_compile_options INTERFACE cxx_std_20)
target_compile_options(uavplan_compile_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${UAVPLAN_WARNINGS_AS_ERRORS}>>:-Werror>
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string copy at -O2/-O3 for correct
  # code (GCC bugs 105329, 105651; fixed in GCC 13), so the warning is off there only.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(UAVPLAN_SANITIZE)
  target_compile_options(uavplan_compile_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(uavplan_compile_options INTERFACE -fsanitize=address,undefined)
endif()
if(UAVPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UAVPLAN_FUZZ needs clang (libFuzzer); use the fuzz preset")
  endif()
  # Coverage instrumentation for libFuzzer, restricted to the readers by the allowlist and
  # without Eigen (fuzz/coverage_*list.txt); the fuzz targets add -fsanitize=fuzzer (the
  # driver).
  target_compile_options(uavplan_compile_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer
    -fsanitize-coverage-allowlist=${PROJECT_SOURCE_DIR}/fuzz/coverage_allowlist.txt
    -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/fuzz/coverage_ignorelist.txt)
  target_link_options(uavplan_compile_options INTERFACE -fsanitize=address,undefined)
endif()
