#pragma once
// pagmo2's optimisers on the DE local replanner's own encoding and objective (optional
// build, UAVPLAN_WITH_PEERS). No pagmo header is exposed.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/local_replanner.hpp"

namespace uavplan {

enum class PagmoAlgorithm {
  De,      ///< pagmo::de (DE/rand/1/exp by default, F 0.8, CR 0.9)
  Sade,    ///< pagmo::sade (self-adaptive DE, jDE adaptation)
  De1220,  ///< pagmo::de1220 (pagmo's jDE/iDE with a variant pool)
  Cmaes,   ///< pagmo::cmaes (sigma0 0.1 of the box, bounds enforced)
  Pso,     ///< pagmo::pso (canonical PSO, variant 5)
};

/// "pagmo-de", "pagmo-sade", "pagmo-de1220", "pagmo-cmaes", "pagmo-pso".
std::string_view to_string(PagmoAlgorithm algorithm) noexcept;
/// Every algorithm, in a stable order.
std::vector<PagmoAlgorithm> pagmo_algorithms();

struct PagmoLocalOptions {
  PagmoAlgorithm algorithm = PagmoAlgorithm::De;
  /// Objective evaluations, the initial population included (rounded down to whole
  /// generations of `population` members; at least one generation).
  std::size_t evaluations = 2'500;
  std::size_t population = 40;
  /// Start from the DE replanner's structured members (the same ones it seeds itself
  /// with) instead of pagmo's uniform random population.
  bool seeded_population = true;
  /// The encoding and objective settings: those of the DE replanner, defaults included.
  DeLocalReplannerOptions replanner{};
  /// The certified detour then pulled taut as the DE replanner pulls its own
  /// (pull_detour_taut, within the problem's time budget counted from the pull's start).
  /// Off by default: the optimiser's own answer. The pull is work beyond `evaluations`, as
  /// it is for ours, so a comparison at equal evaluations gives it to both or to neither.
  bool taut_pull = false;
};

/// Minimises the DE replanner's objective (DetourObjective, cutoff +infinity) over its
/// encoding (DetourSearchSpace) with a pagmo algorithm, then judges like the replanner:
/// the champion, then the best population members in order (replanner.finalists), the
/// first the TrajectoryValidator accepts on approach_from + detour + depart_to wins;
/// without one the champion is returned with its verdict (status Infeasible); with
/// taut_pull, a winner is then pulled taut (the reason says so when it was). The seed
/// is problem.seed; the problem's time budget bounds only the pull (the optimiser's budget
/// is `evaluations`).
/// LocalResult::evaluations is pagmo's count of fitness calls, iterations its generations.
LocalResult run_pagmo_local(const LocalProblem& problem, const PagmoLocalOptions& options);

/// The value pagmo sees for x: the fitness of a pagmo::problem wrapping the objective.
double pagmo_detour_fitness(const LocalProblem& problem, const DeLocalReplannerOptions& options,
                            std::span<const double> x);

}  // namespace uavplan
