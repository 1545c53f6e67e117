#include "uavplan/peers/pagmo_local_peers.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "uavplan/core/deadline.hpp"
#include "uavplan/local/detour_objective.hpp"
#include "uavplan/local/taut_detour.hpp"

namespace uavplan {

namespace {

using Clock = std::chrono::steady_clock;

/// What the pagmo problem evaluates; shared by the copies pagmo makes of the UDP.
struct DetourState {
  DetourState(const LocalProblem& p, const DeLocalReplannerOptions& o)
      : space(p, o), objective(p, space.encoding(), o) {}
  DetourSearchSpace space;
  DetourObjective objective;
};

/// The user-defined problem: one objective, the replanner's box, no constraints.
struct DetourUdp {
  std::shared_ptr<DetourState> state;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {state->objective(x, std::numeric_limits<double>::infinity())};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {state->space.lower(), state->space.upper()};
  }
  std::string get_name() const { return "uavplan DE local replanner objective"; }
};

pagmo::algorithm make_algorithm(PagmoAlgorithm a, unsigned generations, unsigned seed) {
  // Tolerance stops off (0): every run uses its whole evaluation budget, as ours may.
  switch (a) {
    case PagmoAlgorithm::De: return pagmo::algorithm(pagmo::de(generations, 0.8, 0.9, 2u, 0.0, 0.0, seed));
    case PagmoAlgorithm::Sade: return pagmo::algorithm(pagmo::sade(generations, 2u, 1u, 0.0, 0.0, false, seed));
    case PagmoAlgorithm::De1220:
      return pagmo::algorithm(
          pagmo::de1220(generations, pagmo::de1220_statics<void>::allowed_variants, 1u, 0.0, 0.0, false, seed));
    case PagmoAlgorithm::Cmaes:
      return pagmo::algorithm(pagmo::cmaes(generations, -1, -1, -1, -1, 0.1, 0.0, 0.0, false, true, seed));
    case PagmoAlgorithm::Pso:
      return pagmo::algorithm(pagmo::pso(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed));
  }
  return pagmo::algorithm{};
}

}  // namespace

std::string_view to_string(PagmoAlgorithm a) noexcept {
  switch (a) {
    case PagmoAlgorithm::De: return "pagmo-de";
    case PagmoAlgorithm::Sade: return "pagmo-sade";
    case PagmoAlgorithm::De1220: return "pagmo-de1220";
    case PagmoAlgorithm::Cmaes: return "pagmo-cmaes";
    case PagmoAlgorithm::Pso: return "pagmo-pso";
  }
  return "pagmo";
}

std::vector<PagmoAlgorithm> pagmo_algorithms() {
  return {PagmoAlgorithm::De, PagmoAlgorithm::Sade, PagmoAlgorithm::De1220, PagmoAlgorithm::Cmaes, PagmoAlgorithm::Pso};
}

double pagmo_detour_fitness(const LocalProblem& problem, const DeLocalReplannerOptions& options,
                            std::span<const double> x) {
  const pagmo::problem prob{DetourUdp{std::make_shared<DetourState>(problem, options)}};
  return prob.fitness(pagmo::vector_double(x.begin(), x.end()))[0];
}

LocalResult run_pagmo_local(const LocalProblem& problem, const PagmoLocalOptions& options) {
  const auto t0 = Clock::now();
  LocalResult result;
  auto state = std::make_shared<DetourState>(problem, options.replanner);
  const DetourSearchSpace& space = state->space;
  pagmo::problem prob{DetourUdp{state}};

  const std::size_t np = std::max<std::size_t>(options.population, 5);  // cmaes needs 5
  const auto seed = static_cast<unsigned>(problem.seed);
  pagmo::population pop(prob, 0u, seed);
  if (options.seeded_population) {
    for (std::vector<double> x : space.initial_members(np, problem.seed)) {
      for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], space.lower()[j], space.upper()[j]);
      pop.push_back(x);
    }
  } else {
    pop = pagmo::population(prob, np, seed);
  }
  const std::size_t generations =
      std::max<std::size_t>(1, options.evaluations > np ? (options.evaluations - np) / np : 1);
  pagmo::algorithm algo = make_algorithm(options.algorithm, static_cast<unsigned>(generations), seed);
  pop = algo.evolve(pop);

  // The replanner's rule: the champion, then the fittest members in order.
  const auto& xs = pop.get_x();
  const auto& fs = pop.get_f();
  std::vector<std::size_t> order(xs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&fs](std::size_t a, std::size_t b) { return fs[a][0] < fs[b][0]; });
  const std::size_t finalists = std::clamp<std::size_t>(options.replanner.finalists, 1, order.size());
  const DetourEncoding& enc = space.encoding();
  bool feasible = false;
  for (std::size_t f = 0; f <= finalists && !feasible; ++f) {
    const pagmo::vector_double x = f == 0 ? pop.champion_x() : xs[order[f - 1]];
    std::vector<Vec3> detour = enc.decode(x);
    ValidationReport verdict = judge_local_detour(problem, detour);
    feasible = verdict.feasible();
    if (feasible || f == 0) {
      result.detour = std::move(detour);
      result.verdict = std::move(verdict);
    }
  }
  result.cost = problem.cost.evaluate(result.detour);
  result.iterations = generations;
  result.evaluations = static_cast<std::size_t>(pop.get_problem().get_fevals());
  result.stop_reason = "generation limit";
  result.status = feasible ? LocalStatus::Success : LocalStatus::Infeasible;
  result.reason = feasible ? "feasible detour" : "no feasible detour among the champion and the finalists";
  if (options.taut_pull && pull_detour_taut(problem, result, deadline_after(Clock::now(), problem.time_budget_s))) {
    result.reason += ", pulled taut";
  }
  result.wall_time_s = seconds_since(t0);
  return result;
}

}  // namespace uavplan
