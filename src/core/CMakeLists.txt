target_sources(uavplan PRIVATE trajectory.cpp)
