# The peers library: OMPL and pagmo2 behind uavplan's own interfaces. Their headers are
# SYSTEM includes (their warnings are not ours) and private: no public header of
# uavplan_peers includes them, so the CLI and the tests compile without them.
add_library(uavplan_peers STATIC
  ompl_global_planner.cpp
  pagmo_local_peers.cpp
  pop_up_problem.cpp)
add_library(uavplan::peers ALIAS uavplan_peers)

# OMPL 1.5 exports variables, not a target; its include list also names /usr/include and
# Eigen, which are kept out (the first is implicit, the second comes from Eigen3::Eigen).
# Debian 12's list also names libboost_filesystem.so and libboost_system.so, which
# libompl-dev does not install (libompl.so finds its own shared dependencies), so only the
# entries that exist as files are linked.
set(uavplan_ompl_libraries)
foreach(lib IN LISTS OMPL_LIBRARIES)
  if(IS_ABSOLUTE "${lib}" AND EXISTS "${lib}")
    list(APPEND uavplan_ompl_libraries "${lib}")
  endif()
endforeach()
add_library(uavplan_ompl INTERFACE)
target_include_directories(uavplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
target_link_libraries(uavplan_ompl INTERFACE ${uavplan_ompl_libraries})

target_link_libraries(uavplan_peers
  PUBLIC uavplan::uavplan
  PRIVATE uavplan_compile_options uavplan_ompl Pagmo::pagmo)
# Imported targets' include directories are SYSTEM already (Pagmo::pagmo, Boost).

# pagmo2's CMA-ES holds Eigen vectors that libpagmo.so allocates and pagmo_local_peers.cpp
# frees (the algorithm's inline destructor). Eigen frees with std::free where it believes
# malloc aligns to 16 bytes, a belief it drops under AddressSanitizer (Eigen/src/Core/util/
# Memory.h); Debian's libpagmo, built without the sanitizer, allocated with std::malloc,
# so a sanitised build freed through Eigen's own scheme and read before the block (a
# heap-buffer-overflow in ~cmaes). ASan's malloc aligns to 16 bytes as glibc's does, which
# the library relies on already: the peers are told so, as the library was (the whole
# target, so that its files agree on Eigen's allocator; uavplan itself keeps no Eigen
# memory on the heap).
if(UAVPLAN_SANITIZE)
  target_compile_definitions(uavplan_peers PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
