#include "uavplan/local/de_local_replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "local_replan_support.hpp"
#include "uavplan/local/detour_objective.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"

namespace uavplan {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Coordinate pattern search from x (in place) on the same fitness: each coordinate is
/// stepped up and down, steps halve after a sweep that finds nothing. DE is good at
/// finding the basin and slow at its floor; this takes the last metres off cheaply.
double polish(DetourObjective& fitness, std::vector<double>& x, double cost,
              std::span<const double> lower, std::span<const double> upper,
              std::size_t max_evaluations, Clock::time_point deadline,
              std::size_t& evaluations) {
  std::vector<double> step(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) step[j] = 0.02 * (upper[j] - lower[j]);
  std::size_t used = 0;
  while (used < max_evaluations && Clock::now() < deadline) {
    bool improved = false;
    for (std::size_t j = 0; j < x.size() && used < max_evaluations; ++j) {
      if (step[j] < 1.0) continue;
      for (double sign : {1.0, -1.0}) {
        const double keep = x[j];
        x[j] = std::clamp(keep + sign * step[j], lower[j], upper[j]);
        const double c = fitness(x, cost);
        ++used;
        if (c < cost) {
          cost = c;
          improved = true;
          break;
        }
        x[j] = keep;
      }
    }
    if (!improved) {
      bool any = false;
      for (double& s : step) {
        s *= 0.5;
        any |= s >= 1.0;
      }
      if (!any) break;
    }
  }
  evaluations += used;
  return cost;
}

/// The full validator has the last word: it judges the polished winner, then the fittest
/// members in order (`finalists` of them, 0 = the winner alone); the first it accepts is
/// the answer. Without one, the winner is returned with its verdict. Returns whether the
/// detour in `out` is feasible. Candidates are screened (the same verdict, without
/// measuring the violations of the rejected ones); only a winner that no finalist
/// replaces is judged in full, for its report.
bool pick_detour(const LocalProblem& problem, const DetourEncoding& frame, const DeResult& run,
                 std::size_t finalists, LocalResult& out) {
  std::vector<std::size_t> order(run.costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&run](std::size_t a, std::size_t b) { return run.costs[a] < run.costs[b]; });
  const std::size_t dim = run.best.size();
  std::vector<Vec3> detour(frame.waypoints + 2);
  finalists = std::min(finalists, order.size());
  // The winner alone (no finalists) is judged once, in full, below: a screen first would
  // only be done again.
  for (std::size_t f = 0; finalists > 0 && f <= finalists; ++f) {
    const std::span<const double> x =
        f == 0 ? std::span<const double>(run.best)
               : std::span<const double>(run.population.data() + order[f - 1] * dim, dim);
    frame.decode(x, detour);
    ValidationReport verdict = local_detail::screen_detour(problem, detour);
    if (verdict.feasible()) {
      out.detour = detour;
      out.verdict = std::move(verdict);  // a feasible path's screen is its full report
      return true;
    }
  }
  out.detour = frame.decode(run.best);
  out.verdict = local_detail::judge_detour(problem, out.detour);
  return out.verdict.feasible();
}

}  // namespace

std::string_view to_string(DeInitialPopulation start) noexcept {
  switch (start) {
    case DeInitialPopulation::Seeded: return "seeded";
    case DeInitialPopulation::Uniform: return "uniform";
  }
  return "unknown";
}

DeLocalReplanner::DeLocalReplanner(DeLocalReplannerOptions options) : options_(options) {
  if (options_.waypoints == 0) {
    throw std::invalid_argument("DE local replanner: waypoints must be at least 1");
  }
  if (!(options_.evolution_budget_fraction > 0.0 &&
        options_.evolution_budget_fraction <= options_.polish_budget_fraction &&
        options_.polish_budget_fraction <= 1.0)) {
    throw std::invalid_argument(
        "DE local replanner: budget fractions must satisfy 0 < evolution <= polish <= 1");
  }
}

LocalResult DeLocalReplanner::replan(const LocalProblem& problem) {
  const auto t0 = Clock::now();
  LocalResult result;
  if (auto why = local_detail::invalid_problem_reason(problem)) {
    result.status = LocalStatus::InvalidProblem;
    result.reason = *why;
    result.verdict = problem.validator.validate(std::span<const Vec3>{}, std::nullopt);  // too few points: not feasible
    result.wall_time_s = seconds_since(t0);
    return result;
  }
  const DetourSearchSpace space(problem, options_);
  const DetourEncoding& frame = space.encoding();
  const std::vector<double>& lower = space.lower();
  const std::vector<double>& upper = space.upper();
  auto seeds = options_.initial_population == DeInitialPopulation::Seeded
                   ? space.initial_members(options_.de.population, problem.seed)
                   : std::vector<std::vector<double>>{};
  double seeding_s = 0.0;
  if (!seeds.empty() && options_.sparse_astar_seed_budget_fraction > 0.0) {
    const auto a0 = Clock::now();
    LocalProblem first = problem;
    first.time_budget_s = problem.time_budget_s * options_.sparse_astar_seed_budget_fraction;
    const LocalResult lattice = SparseAStarLocalReplanner().replan(first);
    if (lattice.status == LocalStatus::Success) {
      std::vector<double> x = frame.sample(lattice.detour);
      for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], lower[j], upper[j]);
      seeds.back() = std::move(x);
    }
    seeding_s = seconds_since(a0);
  }
  DeOptions de = options_.de;
  de.seed = problem.seed;
  de.stop = problem.stop;
  // What the sparse A* seeding took comes off the evolution's share of the budget.
  de.time_budget_s = std::max(0.0, problem.time_budget_s * options_.evolution_budget_fraction - seeding_s);
  DifferentialEvolution optimiser(lower, upper, de);
  DetourObjective fitness(problem, frame, options_);
  const DifferentialEvolution::BoundedObjective objective =
      [&fitness](std::span<const double> x, double cutoff) { return fitness(x, cutoff); };
  DeResult run = optimiser.minimise(objective, seeds);
  if (options_.polish_evaluations > 0) {
    const auto deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                 problem.time_budget_s * options_.polish_budget_fraction));
    run.best_cost = polish(fitness, run.best, run.best_cost, lower, upper,
                           options_.polish_evaluations, deadline, run.evaluations);
  }

  // When local_start or local_goal itself breaks a constraint no detour can pass, and
  // judging the finalists (a full validation each, the dearest step of a replan when the
  // candidates violate) would only confirm it: the winner alone is judged.
  const bool endpoint_bad = !problem.validator.point_ok(problem.local_start) ||
                            !problem.validator.point_ok(problem.local_goal);
  const bool feasible = pick_detour(problem, frame, run, endpoint_bad ? 0 : options_.finalists, result);
  result.cost = problem.cost.evaluate(result.detour);
  result.iterations = run.generations;
  result.evaluations = run.evaluations;
  result.stop_reason = std::string(to_string(run.stop_reason));
  if (feasible) {
    result.status = LocalStatus::Success;
    result.reason = "feasible detour";
  } else {
    result.status = run.stop_reason == DeStopReason::TimeBudget && !endpoint_bad
                        ? LocalStatus::Budget
                        : LocalStatus::Infeasible;
    result.reason = "no feasible detour found (" + result.stop_reason + "); best candidate: " +
                    local_detail::describe_violations(problem, result.verdict, result.detour.size());
  }
  result.wall_time_s = seconds_since(t0);
  return result;
}

}  // namespace uavplan
