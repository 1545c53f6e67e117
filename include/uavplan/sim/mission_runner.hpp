#pragma once
// One dynamic-planning mission end to end (SPEC §8): global plan on what is known before
// take-off, then the simulated flight with local replanning. Shared by `uavplan run` and
// `uavplan compare`.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/local/local_replanner.hpp"
#include "uavplan/local/local_replanner_factory.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {

struct MissionConfig {
  std::string global_planner = "improved-sparse-astar";
  std::string local_replanner = "de";
  /// Seed of every random choice; nullopt: the scenario's seed.
  std::optional<std::uint64_t> seed;
  PlannerOptions global_options{};
  SimulationOptions simulation{};
  /// Use the global planner as the fallback when every local attempt fails (never with
  /// the "none" local replanner: that flies the reference unchanged).
  bool global_fallback = true;
  /// Handed to the global plan and to the flight (overrides global_options.stop and
  /// simulation.stop): a request ends the mission early with incomplete results.
  StopToken stop{};
};

struct MissionRun {
  std::string global_planner;
  std::string local_replanner;
  std::uint64_t seed = 1;
  /// The reference trajectory as planned before take-off (on the initial map).
  PlanResult global;
  /// Absent when the global planner found no trajectory to fly.
  std::optional<SimulationResult> flight;

  /// The mission reached the goal and the flown path passes the validator at the end.
  bool success() const noexcept { return flight && flight->success(); }
};

/// Plans and flies the scenario. The scenario's map is built once here.
MissionRun run_mission(const Scenario& scenario, const MissionConfig& config);

/// The two halves of run_mission, for callers that fly one reference several times (the
/// global planners are deterministic: `compare` plans once per scene and method).
PlanResult plan_reference(const Scenario& scenario, const EquivalentDigitalMap& map, const MissionConfig& config);
MissionRun fly_reference(const Scenario& scenario, const EquivalentDigitalMap& map, const MissionConfig& config,
                         const PlanResult& reference);

}  // namespace uavplan
