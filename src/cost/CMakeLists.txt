uavplan_component(cost
  PUBLIC_COMPONENTS core map path
  SOURCES
    cost_model.cpp
)
