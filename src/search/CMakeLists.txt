target_sources(uavplan PRIVATE voxel_astar.cpp)
