#pragma once
// The front door (docs/architecture.md, "The facade"): one scenario with the map, the
// validator and the cost it is planned and judged on, owned together, and what users do
// with them. The CLI, the Python package and the tests' worlds come in here; a caller never
// assembles a PlanningProblem of borrowed references by hand.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/core/vec.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/scenario/trajectory_check.hpp"
#include "uavplan/sim/campaign.hpp"
#include "uavplan/sim/mission_runner.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// How to plan: a planner by name (global_planner_names()), its budgets, and parameters
/// that override its defaults by the names GlobalPlanner::parameters() reports.
struct PlanRequest {
  std::string planner = "improved-sparse-astar";
  PlannerOptions budgets{};
  std::vector<PlannerParameter> parameters{};
  /// Another query on the same map; the scenario's start and goal when unset.
  std::optional<Vec3> start;
  std::optional<Vec3> goal;
};

/// One scenario ready to plan on. Building it builds the planning map once (the loader's
/// when it still fits); copies share it, so a Mission is cheap to copy and safe to use
/// from several threads at once (every method is const and the map is immutable).
class Mission {
 public:
  explicit Mission(Scenario scenario);
  /// A scenario file (docs/scenario-format.md); InputError names the file, field and reason.
  static Mission from_file(const std::filesystem::path& path);
  /// YAML text; relative file names in it start at base_dir.
  static Mission from_text(std::string_view yaml, const std::string& source_name = "<text>",
                           const std::filesystem::path& base_dir = std::filesystem::current_path());
  /// A built-in scene by name (builtin_scenario_names(): paper-mountain, paper-urban).
  static Mission builtin(std::string_view name = "paper-mountain");

  const Scenario& scenario() const noexcept;
  /// The map plans are made and certified on (inflated by the certified lateral margin).
  const EquivalentDigitalMap& map() const noexcept;
  std::shared_ptr<const EquivalentDigitalMap> shared_map() const noexcept;
  const TrajectoryValidator& validator() const noexcept;
  const CostModel& cost_model() const noexcept;
  /// l_max of the scenario's start -> goal query (eq. 4).
  double max_range_m() const;

  /// The start -> goal query on this mission's map, validator and cost; it borrows from
  /// this Mission, which must outlive it.
  PlanningProblem problem() const;
  PlanningProblem problem(const Vec3& start, const Vec3& goal) const;

  /// Plans with a planner by name; InputError for an unknown planner or parameter.
  PlanResult plan(const PlanRequest& request = {}) const;
  /// Plans with the caller's own planner (any GlobalPlanner).
  PlanResult plan(GlobalPlanner& planner, const PlannerOptions& options = {}) const;

  /// Judges any list of points (SPEC §4) with the one validator (check_trajectory, on
  /// the planning map itself for a plan without events).
  CheckResult check(std::span<const Vec3> points, const CheckRequest& request = {}) const;

  /// Plans the reference and flies it with the scenario's events (SPEC §8).
  MissionRun fly(const MissionConfig& config = {}) const;
  /// Flies a reference planned before (with plan(), say) instead of planning again.
  MissionRun fly(const PlanResult& reference, const MissionConfig& config) const;

  /// Random pop-up events along the reference, each flown with each local replanner.
  CampaignResult campaign(const CampaignOptions& options = {}) const;

  /// Mission files (qgc-plan, wpl, kml, geojson, csv, or "all") for these waypoints with
  /// the scenario's zones and origin, into out_dir. Returns the files written.
  std::vector<std::filesystem::path> export_files(const Trajectory& waypoints, std::string_view format,
                                                  const std::filesystem::path& out_dir) const;

  /// The three figures of a flight (perspective, top, profile) into out_dir as PNG and/or
  /// SVG ("png", "svg"). Returns the files written.
  std::vector<std::filesystem::path> figures(const MissionRun& run, const std::filesystem::path& out_dir,
                                             std::span<const std::string> formats = {}) const;
  /// The same for a plan alone (no flight).
  std::vector<std::filesystem::path> figures(const PlanResult& plan, const std::filesystem::path& out_dir,
                                             std::span<const std::string> formats = {}) const;

 private:
  struct State;
  std::shared_ptr<const State> state_;
};

}  // namespace uavplan
