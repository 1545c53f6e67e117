target_sources(uavplan PRIVATE
  flyable_path.cpp
  path_piece.cpp)
