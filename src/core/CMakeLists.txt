uavplan_component(core
  PUBLIC_LIBRARIES Eigen3::Eigen
  PRIVATE_LIBRARIES Threads::Threads
  SOURCES
    atomic_file.cpp
    sample_quantile.cpp
    test_hooks.cpp
    trajectory.cpp
)
