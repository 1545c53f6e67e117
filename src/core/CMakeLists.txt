uavplan_component(core
  PUBLIC_LIBRARIES Eigen3::Eigen
  PRIVATE_LIBRARIES Threads::Threads
  SOURCES
    atomic_file.cpp
    large_pages.cpp
    sample_quantile.cpp
    test_hooks.cpp
    trajectory.cpp
)
