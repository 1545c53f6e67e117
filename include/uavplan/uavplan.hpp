#pragma once
// uavplan's public entry point. Most users need only uavplan::Mission:
//
//   #include <uavplan/uavplan.hpp>
//   const uavplan::Mission mission = uavplan::Mission::from_file("scenarios/paper-mountain.yaml");
//   const uavplan::PlanResult plan = mission.plan();  // improved sparse A*; a PlanRequest picks another
//   const uavplan::MissionRun run = mission.fly(plan, {});
//
// and, to extend it, the interfaces people implement: GlobalPlanner (planners/),
// LocalReplanner (local/) and TerrainSource (map/).
#include "uavplan/core/input_error.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/map/terrain_source.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/planners/planner_factory.hpp"
