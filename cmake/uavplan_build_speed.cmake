# Build-time measures (docs/building.md): a cold build on a 2-core machine is most of CI.
#
# Precompiled headers: Eigen, nlohmann-json and GoogleTest cost 2-4 s of parsing each in
# every translation unit that includes them, more than most of our own files take to
# compile, so each of our targets precompiles them once.
set(uavplan_pch_common
  <algorithm> <array> <cmath> <cstddef> <cstdint> <filesystem> <limits> <memory>
  <optional> <span> <sstream> <string> <string_view> <vector> <Eigen/Geometry>)

# uavplan_precompile(target [JSON] [GTEST] [BENCHMARK])
function(uavplan_precompile target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "JSON;GTEST;BENCHMARK" "" "")
  set(headers ${uavplan_pch_common})
  if(arg_JSON)
    list(APPEND headers <nlohmann/json.hpp>)
  endif()
  if(arg_GTEST)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  if(arg_BENCHMARK)
    list(APPEND headers <benchmark/benchmark.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
  target_compile_options(${target} PRIVATE ${uavplan_pch_warning_workaround})
endfunction()

# GCC 12 loses the system-header mark of precompiled headers for its middle-end warnings,
# so libstdc++'s own std::string internals then report -Warray-bounds, -Wstringop-overflow
# and -Wstringop-overread for correct code (not reported without the PCH; fixed in GCC 13).
# Those three are off for GCC 12 on the targets that use a precompiled header only (the
# library and the tests); the CLI and the benchmarks keep them.
set(uavplan_pch_warning_workaround
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread>)
