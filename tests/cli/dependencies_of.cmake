# dependencies_of(program out): what ldd lists for a program, failing if ldd does.
function(dependencies_of program out)
  execute_process(COMMAND ldd ${program} OUTPUT_VARIABLE listed ERROR_VARIABLE errors RESULT_VARIABLE result)
  if(NOT result EQUAL 0 OR NOT listed MATCHES "libc\\.so")
    message(FATAL_ERROR "ldd ${program} failed (${result}): ${errors}")
  endif()
  set(${out} "${listed}" PARENT_SCOPE)
endfunction()
