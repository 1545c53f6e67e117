target_sources(uavplan PRIVATE cost_model.cpp)
