#include "uavplan/sim/mission_runner.hpp"

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

PlanResult plan_reference(const Scenario& scenario, const EquivalentDigitalMap& map, const MissionConfig& config) {
  std::unique_ptr<GlobalPlanner> global = make_global_planner(config.global_planner);
  const TrajectoryValidator validator(map, scenario.vehicle);
  const CostModel cost(map, scenario.cost);
  const PlanningProblem problem{map,
                                scenario.vehicle,
                                validator,
                                cost,
                                scenario.start,
                                scenario.goal,
                                scenario.vehicle.resolved_max_range_m(scenario.start, scenario.goal)};
  PlannerOptions options = config.global_options;
  options.stop = config.stop;
  return global->plan(problem, options);
}

MissionRun fly_reference(const Scenario& scenario, const EquivalentDigitalMap& map, const MissionConfig& config,
                         const PlanResult& reference) {
  MissionRun run;
  run.global_planner = config.global_planner;
  run.local_replanner = config.local_replanner;
  run.seed = config.seed.value_or(scenario.seed);
  run.global = reference;
  if (reference.trajectory.size() < 2) return run;
  std::unique_ptr<LocalReplanner> local = make_local_replanner(config.local_replanner);
  // The fallback belongs to replanning: the "none" local replanner flies the reference unchanged.
  std::unique_ptr<GlobalPlanner> fallback =
      config.global_fallback && local != nullptr ? make_global_planner(config.global_planner) : nullptr;
  SimulationOptions simulation = config.simulation;
  simulation.stop = config.stop;
  const FlightSimulator simulator(map, scenario.vehicle, scenario.cost, simulation);
  run.flight = simulator.run(reference.trajectory.points, scenario.events, local.get(), fallback.get(), run.seed);
  return run;
}

MissionRun run_mission(const Scenario& scenario, const MissionConfig& config) {
  // Check both names before any work.
  (void)make_global_planner(config.global_planner);
  (void)make_local_replanner(config.local_replanner);
  const auto shared_map = shared_planning_map(scenario);
  const EquivalentDigitalMap& map = *shared_map;
  return fly_reference(scenario, map, config, plan_reference(scenario, map, config));
}

}  // namespace uavplan
