# The components include only what they declare (scripts/check_layering.py against the table
# the build writes from src/*/CMakeLists.txt), and the check catches violations planted in a
# copy of the tree.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Layering.IncludesFollowTheDeclaredDependencies
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
                 --table ${PROJECT_BINARY_DIR}/uavplan_layering.txt --root ${PROJECT_SOURCE_DIR})
add_test(NAME Layering.TheCheckCatchesPlantedViolations
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/uavplan_layering.txt)
