uavplan_component(search
  PUBLIC_COMPONENTS core map
  SOURCES
    voxel_astar.cpp
)
