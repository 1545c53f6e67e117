# cmake -DPROGRAM=... -DTWIN=... -DWORK_DIR=... -P peers_beside_the_program.cmake
# In a build with the peers, `uavplan` must not depend on OMPL or pagmo2 (they and what they
# load cost every start-up 0.09 s of CPU; apps/uavplan/CMakeLists.txt): uavplan-peers, its
# twin that `bench peers` runs, must, as the control that the check finds them. And a
# program whose twin is missing must say which file it needs and exit 2, not crash.
include(${CMAKE_CURRENT_LIST_DIR}/dependencies_of.cmake)

dependencies_of(${TWIN} twin)
if(NOT twin MATCHES "libompl\\.so" OR NOT twin MATCHES "libpagmo\\.so")
  message(FATAL_ERROR "the control ${TWIN} runs the peers, yet ldd lists no libompl or libpagmo:\n${twin}")
endif()
dependencies_of(${PROGRAM} program)
if(program MATCHES "[^\n]*lib(ompl|pagmo)\\.so[^\n]*")
  message(FATAL_ERROR "${PROGRAM} loads a peer library at start-up (${CMAKE_MATCH_0}); only its twin "
                      "uavplan-peers may link the peers")
endif()

# Alone in a directory, without its twin.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
file(COPY ${PROGRAM} DESTINATION ${WORK_DIR})
get_filename_component(name ${PROGRAM} NAME)
execute_process(COMMAND ${WORK_DIR}/${name} bench peers unused.yaml
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 2 OR NOT err MATCHES "uavplan-peers, which failed to start")
  message(FATAL_ERROR "without its twin, `bench peers` gave exit ${result} and:\n${out}${err}")
endif()
# With it, the twin runs the command (here: its own error for a missing scenario, exit 2).
file(COPY ${TWIN} DESTINATION ${WORK_DIR})
execute_process(COMMAND ${WORK_DIR}/${name} bench peers ${WORK_DIR}/missing.yaml
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 2 OR NOT err MATCHES "missing\\.yaml" OR err MATCHES "failed to start")
  message(FATAL_ERROR "with its twin, `bench peers` on a missing file gave exit ${result} and:\n${out}${err}")
endif()
# Its options' own errors name the option, exit 2, and come before any planning (no
# scenario is read, no JSON is written).
foreach(bad "--local-seeds;0" "--local-seeds;1001" "--pairs;2;--local-seeds;2" "--de-memory-cr;1.5"
            "--de-tolerance;-1" "--pairs;2;--de-archive;0" "--pairs;2;--de-give-up;0" "--taut-pull;both" "--pairs;2;--taut-pull;none"
            "--only-pair;0" "--pairs;2;--only-pair;2")
  list(GET bad 0 option)
  if(bad MATCHES "--pairs")
    list(GET bad 2 option)
  endif()
  execute_process(COMMAND ${WORK_DIR}/${name} bench peers ${WORK_DIR}/missing.yaml ${bad} --json ${WORK_DIR}/bad.json
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE "-" "\\-" pattern "${option}")
  if(option MATCHES "^--de-" AND bad MATCHES "--pairs")
    set(pattern "--de-\\*")
  endif()
  if(NOT result EQUAL 2 OR NOT err MATCHES "${pattern}" OR EXISTS ${WORK_DIR}/bad.json)
    message(FATAL_ERROR "`bench peers ${bad}` gave exit ${result} and:\n${out}${err}")
  endif()
endforeach()
message(STATUS "${PROGRAM}: no peer library at start-up; `bench peers` runs ${TWIN}")
