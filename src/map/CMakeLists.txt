uavplan_component(map
  PUBLIC_COMPONENTS core path
  SOURCES
    analytic_terrain.cpp
    clearance_floor_bounds.cpp
    equivalent_digital_map.cpp
    footprint_ground.cpp
    grid_dilation.cpp
    grid_terrain.cpp
    height_grid.cpp
    lazy_dilated_grid.cpp
    no_fly_zone.cpp
    polygon.cpp
    shape_intervals.cpp
    threat.cpp
    threat_node_bounds.cpp
    voxel_map.cpp
)
