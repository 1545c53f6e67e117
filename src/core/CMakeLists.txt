target_sources(uavplan PRIVATE sample_quantile.cpp trajectory.cpp)
