target_sources(uavplan PRIVATE sample_quantile.cpp test_hooks.cpp trajectory.cpp)
