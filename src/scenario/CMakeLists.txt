target_sources(uavplan PRIVATE
  random_endpoints.cpp)
