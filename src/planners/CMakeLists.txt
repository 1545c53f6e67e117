target_sources(uavplan PRIVATE plan_status.cpp)
