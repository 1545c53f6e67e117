target_sources(uavplan PRIVATE
  mission.cpp)
