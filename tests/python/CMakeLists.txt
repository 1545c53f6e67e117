# Each file is a ctest test of its own, run by /usr/bin/python3 (the interpreter the
# package is built for) with the package from the build tree, the program beside it for
# the tests that compare with the command line, and the shared data.
set(uavplan_python_tests
  test_scenarios.py test_plan.py test_fly.py test_check.py test_terrain.py test_errors.py
  test_interrupt.py test_files.py test_readme.py test_threat_grid.py)
set(uavplan_python_environment
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;UAVPLAN_CLI=$<TARGET_FILE:uavplan_cli>;UAVPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")

if(UAVPLAN_SANITIZE)
  # Under the sanitizers the interpreter is not instrumented, so the runtimes are preloaded
  # into it (the extension's own would come too late: ASan must be the first library
  # loaded). CPython leaks by design at exit, so leak checking is off for these tests
  # alone; everything else stops at the first report, as in the C++ tests. A subset:
  # the tests of what crosses from Python into the library (dicts, arrays, points; the
  # seeded fuzz of the dict path), seconds each even instrumented. The comparisons with
  # the command line, the interrupt timings and the examples stay in the release run.
  # GCC's runtimes only (the asan preset's compiler); docs/python.md, "Under the sanitizers".
  set(uavplan_python_tests test_errors.py test_threat_grid.py test_terrain.py test_check.py)
  set(uavplan_python_preload "")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    foreach(runtime libasan.so libubsan.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
                      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(IS_ABSOLUTE "${path}" AND EXISTS "${path}")
        list(APPEND uavplan_python_preload ${path})
      endif()
    endforeach()
  endif()
  list(LENGTH uavplan_python_preload found)
  if(NOT found EQUAL 2)
    message(STATUS "uavplan: the Python tests are left out of the sanitizer build (no GCC ASan/UBSan runtimes to preload)")
    return()
  endif()
  string(REPLACE ";" ":" uavplan_python_preload "${uavplan_python_preload}")
  string(APPEND uavplan_python_environment
         ";LD_PRELOAD=${uavplan_python_preload};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
         ";UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

foreach(file ${uavplan_python_tests})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME Python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${uavplan_python_environment}")
endforeach()
if(UAVPLAN_SANITIZE)
  return()
endif()

# The examples of examples/python run as written, each in a directory of its own (they
# write their figures to the current directory).
foreach(example plan_paper_scenes sweep_exposure_weight custom_terrain_grid custom_threat_grid)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/example_${example})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME Python.example_${example}
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
           WORKING_DIRECTORY ${dir})
  set_tests_properties(Python.example_${example} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endforeach()
