uavplan_component(path
  PUBLIC_COMPONENTS core
  SOURCES
    flyable_path.cpp
    path_piece.cpp
)
