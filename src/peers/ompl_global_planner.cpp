#include "uavplan/peers/ompl_global_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "uavplan/core/deadline.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/planner_support.hpp"

namespace uavplan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;

Vec3 to_vec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

void set_state(ob::State* s, const Vec3& p) {
  auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  r->values[0] = p.x();
  r->values[1] = p.y();
  r->values[2] = p.z();
}

/// The validator's point check.
class PointValidity final : public ob::StateValidityChecker {
 public:
  PointValidity(const ob::SpaceInformationPtr& si, const TrajectoryValidator& v)
      : ob::StateValidityChecker(si), validator_(v) {}
  bool isValid(const ob::State* s) const override { return validator_.point_ok(to_vec(s)); }

 private:
  const TrajectoryValidator& validator_;
};

/// The validator's leg checks: segment_ok (bounds, vertical and lateral clearance, no-fly
/// zones, ceiling, exact along the leg) and climb_ok (eq. 7).
class LegValidity final : public ob::MotionValidator {
 public:
  LegValidity(const ob::SpaceInformationPtr& si, const TrajectoryValidator& v)
      : ob::MotionValidator(si), validator_(v) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Vec3 a = to_vec(s1), b = to_vec(s2);
    const bool ok = validator_.climb_ok(a, b) && validator_.segment_ok(a, b);
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }

  /// The last valid point by bisection on segment_ok from s1 (20 halvings); a leg that
  /// climbs too steeply has no valid part beyond s1.
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Vec3 a = to_vec(s1), b = to_vec(s2);
    double good = 0.0;
    if (validator_.climb_ok(a, b)) {
      double bad = 1.0;
      for (int i = 0; i < 20; ++i) {
        const double mid = 0.5 * (good + bad);
        (validator_.segment_ok(a, a + mid * (b - a)) ? good : bad) = mid;
      }
    }
    if (last_valid.first != nullptr) set_state(last_valid.first, a + good * (b - a));
    last_valid.second = good;
    return false;
  }

 private:
  const TrajectoryValidator& validator_;
};

/// J of eq. 13 per motion, with the admissible w1 x distance heuristics.
class JObjective final : public ob::OptimizationObjective {
 public:
  JObjective(const ob::SpaceInformationPtr& si, const CostModel& cost, const Vec3& goal)
      : ob::OptimizationObjective(si), cost_(cost) {
    description_ = "J = w1 length + w2 exposure (CostModel::segment_cost)";
    setCostThreshold(identityCost());  // never satisfied: optimise until the time is up
    setCostToGoHeuristic(
        [this, goal](const ob::State* s, const ob::Goal*) { return ob::Cost(cost_.lower_bound(to_vec(s), goal)); });
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(cost_.segment_cost(to_vec(s1), to_vec(s2)));
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(cost_.lower_bound(to_vec(s1), to_vec(s2)));
  }

 private:
  const CostModel& cost_;
};

struct AltitudeBand {
  double low = 0.0;
  double high = 0.0;
};

/// The lowest altitude any point of the map allows, and the ceiling (see the header).
AltitudeBand altitude_band(const PlanningProblem& p, double headroom_m) {
  const MapBounds& b = p.map.bounds();
  const double step = std::max(p.map.resolution_m(), std::max(b.width_m(), b.depth_m()) / 2000.0);
  double floor_min = std::numeric_limits<double>::infinity();
  double floor_max = -floor_min;
  double ground_max = -floor_min;
  for (double y = b.y_min_m; y <= b.y_max_m + 1e-9; y += step) {
    for (double x = b.x_min_m; x <= b.x_max_m + 1e-9; x += step) {
      const double f = p.map.clearance_floor_m(x, y);
      floor_min = std::min(floor_min, f);
      floor_max = std::max(floor_max, f);
      ground_max = std::max(ground_max, p.map.ground_height_m(x, y));
    }
  }
  const double clearance = p.validator.required_clearance_m();
  AltitudeBand band;
  band.low = std::min({floor_min + clearance, p.start.z(), p.goal.z()});
  const Ceiling& c = p.vehicle.ceiling;
  switch (c.reference) {
    case Ceiling::Reference::AboveDatum: band.high = c.value_m - p.validator.band_allowance_m(); break;
    case Ceiling::Reference::AboveGround: band.high = ground_max + c.value_m - p.validator.band_allowance_m(); break;
    case Ceiling::Reference::None: band.high = floor_max + clearance + headroom_m; break;
  }
  band.high = std::max({band.high, p.start.z(), p.goal.z(), band.low + 1.0});
  return band;
}

ob::PlannerPtr make_planner(const ob::SpaceInformationPtr& si, const OmplPlannerOptions& o) {
  switch (o.kind) {
    case OmplPlannerKind::RrtStar: {
      auto p = std::make_shared<og::RRTstar>(si);
      if (o.range_m > 0.0) p->setRange(o.range_m);
      return p;
    }
    case OmplPlannerKind::InformedRrtStar: {
      auto p = std::make_shared<og::InformedRRTstar>(si);
      if (o.range_m > 0.0) p->setRange(o.range_m);
      return p;
    }
    case OmplPlannerKind::BitStar: return std::make_shared<og::BITstar>(si);
    case OmplPlannerKind::RrtConnect: {
      auto p = std::make_shared<og::RRTConnect>(si);
      if (o.range_m > 0.0) p->setRange(o.range_m);
      return p;
    }
  }
  return nullptr;
}

std::vector<Vec3> to_points(const std::vector<const ob::State*>& states) {
  std::vector<Vec3> out;
  out.reserve(states.size());
  for (const ob::State* s : states) out.push_back(to_vec(s));
  return out;
}

}  // namespace

std::string_view to_string(OmplPlannerKind kind) noexcept {
  switch (kind) {
    case OmplPlannerKind::RrtStar: return "ompl-rrtstar";
    case OmplPlannerKind::InformedRrtStar: return "ompl-informed-rrtstar";
    case OmplPlannerKind::BitStar: return "ompl-bitstar";
    case OmplPlannerKind::RrtConnect: return "ompl-rrtconnect";
  }
  return "ompl";
}

std::vector<std::string> ompl_planner_names() {
  std::vector<std::string> out;
  for (OmplPlannerKind k : {OmplPlannerKind::RrtStar, OmplPlannerKind::InformedRrtStar, OmplPlannerKind::BitStar,
                            OmplPlannerKind::RrtConnect}) {
    out.emplace_back(to_string(k));
  }
  return out;
}

std::unique_ptr<GlobalPlanner> make_ompl_planner(std::string_view name) {
  for (OmplPlannerKind k : {OmplPlannerKind::RrtStar, OmplPlannerKind::InformedRrtStar, OmplPlannerKind::BitStar,
                            OmplPlannerKind::RrtConnect}) {
    if (name == to_string(k)) return std::make_unique<OmplGlobalPlanner>(OmplPlannerOptions{.kind = k});
  }
  std::string valid;
  for (const auto& n : ompl_planner_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "planner", "unknown OMPL planner '" + std::string(name) + "' (valid: " + valid + ")");
}

void set_ompl_seed(std::uint32_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] { ompl::RNG::setSeed(seed); });
}

PlanResult judge_waypoints(const PlanningProblem& problem, std::vector<Vec3> points) {
  PlanResult r;
  r.status = PlanStatus::Success;
  finish_plan_result(problem, std::move(points), r);
  return r;
}

OmplGlobalPlanner::OmplGlobalPlanner(OmplPlannerOptions options) : options_(options) {}
OmplGlobalPlanner::~OmplGlobalPlanner() = default;

std::vector<PlannerParameter> OmplGlobalPlanner::parameters() const {
  return {{"range_m", options_.range_m}, {"headroom_m", options_.headroom_m}};
}

PlanResult OmplGlobalPlanner::plan(const PlanningProblem& problem, const PlannerOptions& options) {
  const auto t0 = Clock::now();
  history_.clear();
  PlanResult result;
  if (!check_endpoints(problem, result)) {
    finish_plan_result(problem, {}, result);
    result.stats.wall_time_s = seconds_since(t0);
    return result;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  const MapBounds& mb = problem.map.bounds();
  const AltitudeBand band = altitude_band(problem, options_.headroom_m);
  ob::RealVectorBounds bounds(3);
  bounds.setLow(0, mb.x_min_m);
  bounds.setHigh(0, mb.x_max_m);
  bounds.setLow(1, mb.y_min_m);
  bounds.setHigh(1, mb.y_max_m);
  bounds.setLow(2, band.low);
  bounds.setHigh(2, band.high);
  space->setBounds(bounds);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<PointValidity>(si, problem.validator));
  si->setMotionValidator(std::make_shared<LegValidity>(si, problem.validator));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  set_state(start.get(), problem.start);
  set_state(goal.get(), problem.goal);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(std::make_shared<JObjective>(si, problem.cost, problem.goal));

  Clock::time_point solve_start;
  pdef->setIntermediateSolutionCallback(
      [this, &solve_start](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost cost) {
        const double t = seconds_since(solve_start);
        history_.push_back({t, cost.value(), to_points(states)});
      });

  ob::PlannerPtr planner = make_planner(si, options_);
  planner->setProblemDefinition(pdef);
  planner->setup();
  solve_start = Clock::now();
  const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(options.time_budget_s));
  const double solve_s = seconds_since(solve_start);

  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  std::vector<Vec3> best;
  if (exact) {
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) best.push_back(to_vec(path->getState(i)));
  }
  for (OmplSolution& s : history_) {
    // The callbacks report the states goal first; RRT* leaves out the start and the goal,
    // BIT* keeps them. Every path is made start .. goal.
    std::reverse(s.points.begin(), s.points.end());
    if (s.points.empty() || s.points.front() != problem.start) s.points.insert(s.points.begin(), problem.start);
    if (s.points.back() != problem.goal) s.points.push_back(problem.goal);
  }
  if (exact && history_.empty()) {  // a planner without intermediate reports (RRTConnect)
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    history_.push_back({solve_s, path->cost(pdef->getOptimizationObjective()).value(), best});
  }
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  result.stats.nodes_generated = data.numVertices();

  if (exact) {
    result.status = PlanStatus::Success;
    result.reason = std::string(name()) + ": " + status.asString();
    finish_plan_result(problem, std::move(best), result);
  } else {
    result.status = status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                        ? PlanStatus::TimeBudget
                        : PlanStatus::NoPath;
    result.reason = std::string(name()) + ": no exact solution (" + status.asString() + ")";
    finish_plan_result(problem, {}, result);
  }
  result.stats.wall_time_s = seconds_since(t0);
  return result;
}

}  // namespace uavplan
