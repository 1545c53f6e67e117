# libFuzzer targets (issue 11): one per reader, built by the fuzz preset and run by
# fuzz/run.sh (docs/robustness.md). The library is instrumented through
# uavplan_compile_options (UAVPLAN_FUZZ); the targets add libFuzzer's driver.
function(uavplan_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE uavplan::uavplan uavplan_compile_options)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

foreach(reader scenario_loader trajectory_csv qgc_plan wpl moving_ai_3d moving_ai_2d airspace)
  uavplan_add_fuzzer(fuzz_${reader})
endforeach()
