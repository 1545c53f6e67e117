# Each file is a ctest test of its own, run by /usr/bin/python3 (the interpreter the
# package is built for) with the package from the build tree, the program beside it for
# the tests that compare with the command line, and the shared data.
set(uavplan_python_tests
  test_scenarios.py test_plan.py test_fly.py test_check.py test_terrain.py test_errors.py
  test_interrupt.py test_files.py test_readme.py)
foreach(file ${uavplan_python_tests})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME Python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;UAVPLAN_CLI=$<TARGET_FILE:uavplan_cli>;UAVPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# The examples of examples/python run as written, each in a directory of its own (they
# write their figures to the current directory).
foreach(example plan_paper_scenes sweep_exposure_weight custom_terrain_grid)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/example_${example})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME Python.example_${example}
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
           WORKING_DIRECTORY ${dir})
  set_tests_properties(Python.example_${example} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endforeach()
