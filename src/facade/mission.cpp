#include "uavplan/facade/mission.hpp"

#include <algorithm>
#include <utility>

#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/mission_export.hpp"
#include "uavplan/local/local_replanner_factory.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/plot/mission_figures.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {

// Built once and never changed: the validator and the cost borrow the map, so all three
// live together at one address that copies of the Mission share.
struct Mission::State {
  Scenario scenario;
  std::shared_ptr<const EquivalentDigitalMap> map;
  TrajectoryValidator validator;
  CostModel cost;

  explicit State(Scenario s, std::shared_ptr<const EquivalentDigitalMap> m)
      : scenario(std::move(s)), map(std::move(m)), validator(*map, scenario.vehicle), cost(*map, scenario.cost) {}
};

Mission::Mission(Scenario scenario) {
  auto map = shared_planning_map(scenario);
  // The map is held here now; the scenario's copy would keep a second reference to it
  // alive in every Scenario copied out of scenario().
  scenario.checked_map.reset();
  state_ = std::make_shared<const State>(std::move(scenario), std::move(map));
}

Mission Mission::from_file(const std::filesystem::path& path) { return Mission(load_scenario_file(path)); }

Mission Mission::from_text(std::string_view yaml, const std::string& source_name,
                           const std::filesystem::path& base_dir) {
  return Mission(load_scenario_text(yaml, source_name, base_dir));
}

Mission Mission::builtin(std::string_view name) { return Mission(builtin_scenario(name)); }

const Scenario& Mission::scenario() const noexcept { return state_->scenario; }
const EquivalentDigitalMap& Mission::map() const noexcept { return *state_->map; }
std::shared_ptr<const EquivalentDigitalMap> Mission::shared_map() const noexcept { return state_->map; }
const TrajectoryValidator& Mission::validator() const noexcept { return state_->validator; }
const CostModel& Mission::cost_model() const noexcept { return state_->cost; }

double Mission::max_range_m() const {
  const Scenario& s = scenario();
  return s.vehicle.resolved_max_range_m(s.start, s.goal);
}

PlanningProblem Mission::problem() const { return problem(scenario().start, scenario().goal); }

PlanningProblem Mission::problem(const Vec3& start, const Vec3& goal) const {
  const State& s = *state_;
  return PlanningProblem{*s.map,
                         s.scenario.vehicle,
                         s.validator,
                         s.cost,
                         start,
                         goal,
                         s.scenario.vehicle.resolved_max_range_m(start, goal)};
}

PlanResult Mission::plan(const PlanRequest& request) const {
  const std::unique_ptr<GlobalPlanner> planner = make_global_planner(request.planner, request.parameters);
  const Scenario& s = scenario();
  return planner->plan(problem(request.start.value_or(s.start), request.goal.value_or(s.goal)), request.budgets);
}

PlanResult Mission::plan(GlobalPlanner& planner, const PlannerOptions& options) const {
  return planner.plan(problem(), options);
}

CheckResult Mission::check(std::span<const Vec3> points, const CheckRequest& request) const {
  return check_trajectory(scenario(), *judging_map(scenario(), request, state_->map), points, request);
}

MissionRun Mission::fly(const MissionConfig& config) const {
  (void)make_local_replanner(config.local_replanner);  // a bad name fails before the plan
  return fly(plan_reference(scenario(), map(), config), config);
}

MissionRun Mission::fly(const PlanResult& reference, const MissionConfig& config) const {
  return fly_reference(scenario(), map(), config, reference);
}

CampaignResult Mission::campaign(const CampaignOptions& options) const { return run_campaign(scenario(), options); }

std::vector<std::filesystem::path> Mission::export_files(const Trajectory& waypoints, std::string_view format,
                                                         const std::filesystem::path& out_dir) const {
  return export_mission(scenario(), waypoints, format, out_dir);
}

namespace {

std::vector<plot::FigureFormat> figure_formats(std::span<const std::string> names) {
  std::vector<plot::FigureFormat> formats;
  for (const std::string& n : names) {
    const std::optional<plot::FigureFormat> f = plot::figure_format_named(n);
    if (!f) throw InputError("", "formats", "unknown figure format '" + n + "' (valid: png, svg)");
    if (std::find(formats.begin(), formats.end(), *f) == formats.end()) formats.push_back(*f);
  }
  if (formats.empty()) formats.push_back(plot::FigureFormat::Png);
  return formats;
}

}  // namespace

std::vector<std::filesystem::path> Mission::figures(const MissionRun& run, const std::filesystem::path& out_dir,
                                                    std::span<const std::string> formats) const {
  const std::vector<plot::FigureFormat> f = figure_formats(formats);
  const plot::MissionFigureInput input = plot::mission_figure_input(scenario(), run, scenario().name);
  return plot::draw_run_figures(input.map ? *input.map : map(), input.data, out_dir, f);
}

std::vector<std::filesystem::path> Mission::figures(const PlanResult& plan, const std::filesystem::path& out_dir,
                                                    std::span<const std::string> formats) const {
  MissionRun run;
  run.global = plan;
  return figures(run, out_dir, formats);
}

}  // namespace uavplan
