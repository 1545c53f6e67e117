target_sources(uavplan PRIVATE
  pop_up_event.cpp
  random_endpoints.cpp)
