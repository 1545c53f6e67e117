#include "uavplan/sim/mission_runner.hpp"

#include "uavplan/core/input_error.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

std::vector<std::string> local_replanner_names() {
  // The paper's DE and the ablation's rows, each with one of our additions; any other
  // combination is taken too (make_local_replanner), but is not a row anyone reads.
  return {"de",          "de-chord",        "de-lattice",         "de-paper",   "de-paper+seed",
          "de-paper+polish", "de-paper+shade", "de-paper+rescue", "de-paper+finalists",
          "de-paper+stall", "sparse-astar",    "none"};
}

std::unique_ptr<LocalReplanner> make_local_replanner(std::string_view name) {
  if (name == "de") return std::make_unique<DeLocalReplanner>();
  if (name == "de-chord") {
    // The chord frame alone, without the lattice frame's rescue: DE as it was before the
    // rescue became the default (docs/local-replanning.md, "A lattice frame").
    DeLocalReplannerOptions o;
    o.lattice_frame_budget_fraction = 0.0;
    return std::make_unique<DeLocalReplanner>(o);
  }
  if (name == "de-lattice") {
    // DE in both frames, the chord's and the local sparse A*'s detour's
    // (docs/local-replanning.md, "A lattice frame").
    DeLocalReplannerOptions o;
    o.lattice_frame_budget_fraction = 0.3;
    o.lattice_use = DeLatticeUse::Beside;
    return std::make_unique<DeLocalReplanner>(o);
  }
  if (const std::optional<DeAdditions> additions = parse_paper_de_name(name)) {
    return std::make_unique<DeLocalReplanner>(paper_de_options(*additions));
  }
  if (name == "sparse-astar") return std::make_unique<SparseAStarLocalReplanner>();
  if (name == "none") return nullptr;
  std::string valid;
  for (const auto& n : local_replanner_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "--local", "unknown local replanner '" + std::string(name) + "' (valid: " + valid + ")");
}

PlanResult plan_reference(const Scenario& scenario, const EquivalentDigitalMap& map,
                          const MissionConfig& config) {
  std::unique_ptr<GlobalPlanner> global = make_global_planner(config.global_planner);
  const TrajectoryValidator validator(map, scenario.vehicle);
  const CostModel cost(map, scenario.cost);
  const PlanningProblem problem{map,
                                scenario.vehicle,
                                validator,
                                cost,
                                scenario.start,
                                scenario.goal,
                                scenario.vehicle.resolved_max_range_m(scenario.start, scenario.goal),
                                std::nullopt,
                                std::nullopt};
  PlannerOptions options = config.global_options;
  options.stop = config.stop;
  return global->plan(problem, options);
}

MissionRun fly_reference(const Scenario& scenario, const EquivalentDigitalMap& map,
                         const MissionConfig& config, const PlanResult& reference) {
  MissionRun run;
  run.global_planner = config.global_planner;
  run.local_replanner = config.local_replanner;
  run.seed = config.seed.value_or(scenario.seed);
  run.global = reference;
  if (reference.trajectory.size() < 2) return run;
  std::unique_ptr<LocalReplanner> local = make_local_replanner(config.local_replanner);
  // The fallback belongs to replanning: "--local none" flies the reference unchanged.
  std::unique_ptr<GlobalPlanner> fallback = config.global_fallback && local != nullptr
                                                ? make_global_planner(config.global_planner)
                                                : nullptr;
  SimulationOptions simulation = config.simulation;
  simulation.stop = config.stop;
  const FlightSimulator simulator(map, scenario.vehicle, scenario.cost, simulation);
  run.flight = simulator.run(reference.trajectory.points, scenario.events, local.get(), fallback.get(),
                             run.seed);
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
