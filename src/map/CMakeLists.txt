target_sources(uavplan PRIVATE
  analytic_terrain.cpp
  equivalent_digital_map.cpp
  height_grid.cpp
  no_fly_zone.cpp
  polygon.cpp
  threat.cpp
  voxel_map.cpp)
