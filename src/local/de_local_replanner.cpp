#include "uavplan/local/de_local_replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

#include "local_replan_support.hpp"
#include "uavplan/core/deadline.hpp"
#include "uavplan/local/detour_objective.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
#include "uavplan/local/taut_detour.hpp"

namespace uavplan {

namespace {

using Clock = std::chrono::steady_clock;

/// Coordinate pattern search from x (in place) on the same fitness: each coordinate is
/// stepped up and down, steps halve after a sweep that finds nothing. DE is good at
/// finding the basin and slow at its floor; this takes the last metres off cheaply.
double polish(DetourObjective& fitness, std::vector<double>& x, double cost, std::span<const double> lower,
              std::span<const double> upper, std::size_t max_evaluations, Clock::time_point deadline,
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
/// detour in `out` is feasible, and sets its detour, verdict and cost. Candidates are
/// screened (the same verdict, without measuring the violations of the rejected ones);
/// only a winner that no finalist replaces is judged in full, for its report.
bool pick_detour(const LocalProblem& problem, const DetourEncoding& frame, const DeResult& run, std::size_t finalists,
                 Clock::time_point deadline, LocalResult& out) {
  std::vector<std::size_t> order(run.costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&run](std::size_t a, std::size_t b) { return run.costs[a] < run.costs[b]; });
  const std::size_t dim = run.best.size();
  std::vector<Vec3> detour(frame.waypoints + 2);
  finalists = std::min(finalists, order.size());
  // A lattice frame's own detour (x = 0) is feasible when the lattice search said so; DE
  // may have traded it for members its coarse fitness prefers, so the answer is never a
  // feasible detour dearer than it (nor none, when it is feasible).
  std::optional<std::pair<std::vector<Vec3>, ValidationReport>> lattice;
  if (!frame.base_points.empty() && finalists > 0) {
    frame.decode(std::vector<double>(dim, 0.0), detour);
    ValidationReport verdict = local_detail::screen_detour(problem, detour);
    if (verdict.feasible()) lattice.emplace(detour, std::move(verdict));
  }
  auto take = [&](std::vector<Vec3> d, ValidationReport verdict) {
    out.detour = std::move(d);
    out.verdict = std::move(verdict);
    out.cost = problem.cost.evaluate(out.detour);
    return out.verdict.feasible();
  };
  // The winner alone (no finalists) is judged once, in full, below: a screen first would
  // only be done again.
  // Past the problem's deadline the screens stop; and when the clock ended the evolution
  // (or it gave up, having found nothing feasible), an infeasible winner keeps its screen's report (the same verdict,
  // its violations not all listed: only the reason's text reads them) instead of a full judgement, which took 2-5 ms on
  // the mountain (half a 10 ms budget).
  std::optional<ValidationReport> winner_screen;
  for (std::size_t f = 0; finalists > 0 && f <= finalists; ++f) {
    if (f > 0 && (Clock::now() >= deadline || problem.stop.stop_requested())) break;
    const std::span<const double> x = f == 0 ? std::span<const double>(run.best)
                                             : std::span<const double>(run.population.data() + order[f - 1] * dim, dim);
    frame.decode(x, detour);
    ValidationReport verdict = local_detail::screen_detour(problem, detour);
    if (f == 0 && !verdict.feasible()) winner_screen = verdict;
    if (verdict.feasible()) {
      take(detour, std::move(verdict));  // a feasible path's screen is its full report
      if (lattice) {
        const auto lattice_cost = problem.cost.evaluate(lattice->first);
        if (lattice_cost.total < out.cost.total) {
          out.detour = std::move(lattice->first);
          out.verdict = std::move(lattice->second);
          out.cost = lattice_cost;
        }
      }
      return true;
    }
  }
  if (lattice) return take(std::move(lattice->first), std::move(lattice->second));
  std::vector<Vec3> winner = frame.decode(run.best);
  const bool cut_short = run.stop_reason == DeStopReason::TimeBudget || run.stop_reason == DeStopReason::GaveUp;
  if (winner_screen && (cut_short || Clock::now() >= deadline)) {
    return take(std::move(winner), std::move(*winner_screen));
  }
  ValidationReport verdict = local_detail::judge_detour(problem, winner);
  return take(std::move(winner), std::move(verdict));
}

/// The local sparse A* on the problem with `fraction` of its budget; seconds: its time.
LocalResult lattice_search(const LocalProblem& problem, const DeLocalReplannerOptions& o, double fraction,
                           double& seconds) {
  const auto a0 = Clock::now();
  LocalProblem first = problem;
  first.time_budget_s = problem.time_budget_s * fraction;
  LocalResult lattice = SparseAStarLocalReplanner(o.lattice_search).replan(first);
  seconds = seconds_since(a0);
  return lattice;
}

/// DeLocalReplannerOptions::give_up_generations' rule over `fitness`: asked once a
/// generation, it keeps the best fitness of each generation (the population's best, as
/// selection is greedy) to see whether the last half-window still gained.
DeOptions::GiveUp give_up_rule(const DetourObjective& fitness, const DeLocalReplannerOptions& o) {
  struct Rule {
    const DetourObjective* fitness;
    std::size_t after;
    double gain;
    std::vector<double> best{};
    bool operator()(std::size_t generations) {
      best.push_back(fitness->best_fitness());
      if (generations < after || fitness->feasible_evaluations() > 0) return false;
      const double then = best[best.size() - 1 - std::min(best.size() - 1, after / 2)];
      return !(best.back() < then - gain * std::abs(then));
    }
  };
  return Rule{&fitness, o.give_up_generations, o.give_up_improvement};
}

/// One evolution in one frame: DE from the frame's starting members, the polish, the
/// finalists judged. seeding_s: what the lattice search took, off the evolution's share.
LocalResult evolve(const DeLocalReplannerOptions& options, const LocalProblem& problem, const DetourSearchSpace& space,
                   double seeding_s, Clock::time_point t0) {
  LocalResult result;
  const DetourEncoding& frame = space.encoding();
  const std::vector<double>& lower = space.lower();
  const std::vector<double>& upper = space.upper();
  auto seeds = options.initial_population == DeInitialPopulation::Seeded
                   ? space.initial_members(options.de.population, problem.seed)
                   : std::vector<std::vector<double>>{};
  if (!seeds.empty() && options.sparse_astar_seed_budget_fraction > 0.0 && frame.base_points.empty()) {
    double search_s = 0.0;
    const LocalResult lattice = lattice_search(problem, options, options.sparse_astar_seed_budget_fraction, search_s);
    if (lattice.status == LocalStatus::Success) {
      std::vector<double> x = frame.sample(lattice.detour);
      for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], lower[j], upper[j]);
      seeds.back() = std::move(x);
    }
    seeding_s += search_s;
  }
  DetourObjective fitness(problem, frame, options);
  DeOptions de = options.de;
  de.seed = problem.seed;
  de.stop = problem.stop;
  if (options.give_up_generations > 0) de.give_up = give_up_rule(fitness, options);
  // What the sparse A* seeding took comes off the evolution's share of the budget. A
  // search that overran it (it reads the clock every 16 expansions) leaves the
  // evolution an instant: the starting members are still evaluated and judged.
  constexpr double instant_s = 1e-6;
  de.time_budget_s = std::max(instant_s, problem.time_budget_s * options.evolution_budget_fraction - seeding_s);
  DifferentialEvolution optimiser(lower, upper, de);
  const DifferentialEvolution::BoundedObjective objective = [&fitness](std::span<const double> x, double cutoff) {
    return fitness(x, cutoff);
  };
  DeResult run = optimiser.minimise(objective, seeds);
  // A frame given up found nothing feasible to polish.
  if (options.polish_evaluations > 0 && run.stop_reason != DeStopReason::GaveUp) {
    const auto deadline = deadline_after(t0, problem.time_budget_s * options.polish_budget_fraction);
    run.best_cost =
        polish(fitness, run.best, run.best_cost, lower, upper, options.polish_evaluations, deadline, run.evaluations);
  }

  // When local_start or local_goal itself breaks a constraint no detour can pass, and
  // judging the finalists (a full validation each, the dearest step of a replan when the
  // candidates violate) would only confirm it: the winner alone is judged.
  const bool endpoint_bad =
      !problem.validator.point_ok(problem.local_start) || !problem.validator.point_ok(problem.local_goal);
  const auto deadline = deadline_after(t0, problem.time_budget_s);
  const bool feasible = pick_detour(problem, frame, run, endpoint_bad ? 0 : options.finalists, deadline, result);
  result.iterations = run.generations;
  result.evaluations = run.evaluations;
  result.stop_reason = std::string(to_string(run.stop_reason));
  if (feasible) {
    result.status = LocalStatus::Success;
    result.reason = "feasible detour";
  } else {
    result.status =
        run.stop_reason == DeStopReason::TimeBudget && !endpoint_bad ? LocalStatus::Budget : LocalStatus::Infeasible;
    result.reason = "no feasible detour found (" + result.stop_reason + "); best candidate: " +
                    local_detail::describe_violations(problem, result.verdict, result.detour.size());
  }
  return result;
}

/// The better of two replans of one problem (a feasible detour first, then the lower J),
/// in `into`, counting both replans' generations and evaluations.
void keep_better(LocalResult& into, LocalResult other) {
  const bool ok_into = into.status == LocalStatus::Success, ok_other = other.status == LocalStatus::Success;
  const std::size_t evaluations = into.evaluations + other.evaluations,
                    generations = into.iterations + other.iterations;
  if (ok_other != ok_into ? ok_other : other.cost.total < into.cost.total) into = std::move(other);
  into.evaluations = evaluations;
  into.iterations = generations;
}

/// The local sparse A*, with its share of the problem's budget, and the lattice frame
/// round its detour; none when it finds none (or one without a turn). seconds: its time.
std::optional<DetourSearchSpace> make_lattice_space(const LocalProblem& problem, const DeLocalReplannerOptions& o,
                                                    double& seconds) {
  const LocalResult lattice = lattice_search(problem, o, o.lattice_frame_budget_fraction, seconds);
  if (lattice.status != LocalStatus::Success || lattice.detour.size() < 3) return std::nullopt;
  std::optional<DetourSearchSpace> space(std::in_place, problem, o, lattice.detour);
  if (space->encoding().waypoints == 0) return std::nullopt;
  return space;
}

/// `o` with its counts of work (generations, the give-up, the lattice search's
/// expansions) multiplied by the problem's work_scale (LocalProblem).
DeLocalReplannerOptions scaled_counts(const DeLocalReplannerOptions& o, double scale) {
  if (!(scale > 1.0) || !std::isfinite(scale)) return o;
  const auto times = [scale](std::size_t n) {
    const double m = std::round(double(n) * scale);
    return m < 1e18 ? std::size_t(m) : std::size_t(1e18);
  };
  DeLocalReplannerOptions more = o;
  more.de.max_generations = times(o.de.max_generations);
  more.give_up_generations = times(o.give_up_generations);
  more.lattice_search.node_budget = times(o.lattice_search.node_budget);
  return more;
}

/// J of the lattice search's own detour (the lattice frame at x = 0).
double lattice_detour_cost(const LocalProblem& problem, const DetourSearchSpace& lattice) {
  return problem.cost.evaluate(lattice.encoding().decode(std::vector<double>(lattice.lower().size(), 0.0))).total;
}

}  // namespace

std::string_view to_string(DeInitialPopulation start) noexcept {
  switch (start) {
    case DeInitialPopulation::Seeded: return "seeded";
    case DeInitialPopulation::Uniform: return "uniform";
  }
  return "unknown";
}

namespace {

/// The additions in the order their names are spelt (paper_de_options' naming).
struct AdditionName {
  std::string_view suffix;
  bool DeAdditions::*flag;
};
constexpr AdditionName addition_names[] = {
    {"+seed", &DeAdditions::seeding},  {"+polish", &DeAdditions::polish},       {"+shade", &DeAdditions::shade},
    {"+rescue", &DeAdditions::rescue}, {"+finalists", &DeAdditions::finalists}, {"+stall", &DeAdditions::stall},
    {"+taut", &DeAdditions::taut},
};
constexpr std::string_view paper_name = "de-paper";

}  // namespace

DeLocalReplannerOptions paper_de_options(DeAdditions additions) {
  // Each addition is taken from our defaults rather than restated, so that with all of
  // them this is `de` exactly, and an ablation row cannot drift from the replanner it
  // explains. The encoding, the fitness and the split of the budget are shared: the
  // paper leaves them open, and the validator's verdict needs the same question asked.
  const DeLocalReplannerOptions ours;
  DeLocalReplannerOptions o;
  o.de = DeOptions{};  // Table 1, rand/1/bin, the spread stop, no stall stop
  if (additions.shade) o.de.strategy = ours.de.strategy;
  // Our stop rules come together: the stall stop, the count of generations and the give-up
  // of a frame with nothing feasible (the paper's DE stops on its spread or 20,000).
  if (additions.stall) {
    o.de.stall_generations = ours.de.stall_generations;
    o.de.max_generations = ours.de.max_generations;
    o.give_up_generations = ours.give_up_generations;
  } else {
    o.give_up_generations = 0;
  }
  o.initial_population = additions.seeding ? ours.initial_population : DeInitialPopulation::Uniform;
  o.polish_evaluations = additions.polish ? ours.polish_evaluations : 0;
  o.lattice_frame_budget_fraction = additions.rescue ? ours.lattice_frame_budget_fraction : 0.0;
  o.lattice_use = ours.lattice_use;
  o.finalists = additions.finalists ? ours.finalists : 0;
  o.sparse_astar_seed_budget_fraction = 0.0;
  o.taut_pull = additions.taut && ours.taut_pull;
  o.name = paper_name;
  for (const AdditionName& a : addition_names) {
    if (additions.*a.flag) o.name += a.suffix;
  }
  return o;
}

std::optional<DeAdditions> parse_paper_de_name(std::string_view name) {
  if (!name.starts_with(paper_name)) return std::nullopt;
  name.remove_prefix(paper_name.size());
  DeAdditions additions;
  while (!name.empty()) {
    const AdditionName* match = nullptr;
    for (const AdditionName& a : addition_names) {
      // "+seed" must not match the start of a longer suffix: the next one begins with '+'.
      if (name.starts_with(a.suffix) && (name.size() == a.suffix.size() || name[a.suffix.size()] == '+')) {
        match = &a;
      }
    }
    if (match == nullptr || additions.*match->flag) return std::nullopt;
    additions.*match->flag = true;
    name.remove_prefix(match->suffix.size());
  }
  return additions;
}

namespace {

/// The counts that bound a call's work, checked when the replanner is made rather than at
/// its first replan in flight. DifferentialEvolution checks its own options on a box of
/// one dimension.
void validate_work_bounds(const DeLocalReplannerOptions& o) {
  const auto fraction_ok = [](double f) { return f >= 0.0 && f <= 1.0; };
  if (!fraction_ok(o.lattice_frame_budget_fraction) || !fraction_ok(o.sparse_astar_seed_budget_fraction)) {
    throw std::invalid_argument(
        "DE local replanner: lattice_frame_budget_fraction and sparse_astar_seed_budget_fraction must be in [0, 1]");
  }
  const bool searches = o.lattice_frame_budget_fraction > 0.0 || o.sparse_astar_seed_budget_fraction > 0.0;
  if (searches && o.lattice_search.node_budget == 0) {
    throw std::invalid_argument(
        "DE local replanner: lattice_search.node_budget must be at least 1 expansion when the lattice frame or the "
        "sparse A* seeding is on");
  }
  if (!(o.give_up_improvement >= 0.0 && o.give_up_improvement < 1.0)) {
    throw std::invalid_argument("DE local replanner: give_up_improvement must be in [0, 1)");
  }
  DifferentialEvolution check({0.0}, {1.0}, o.de);
  (void)check;
}

}  // namespace

DeLocalReplanner::DeLocalReplanner(DeLocalReplannerOptions options) : options_(options) {
  if (options_.waypoints == 0) { throw std::invalid_argument("DE local replanner: waypoints must be at least 1"); }
  if (!(options_.evolution_budget_fraction > 0.0 &&
        options_.evolution_budget_fraction <= options_.polish_budget_fraction &&
        options_.polish_budget_fraction <= 1.0)) {
    throw std::invalid_argument("DE local replanner: budget fractions must satisfy 0 < evolution <= polish <= 1");
  }
  validate_work_bounds(options_);
  // Every DE the CLI names pulls its detour taut: one that does not must not pass for it.
  if (!options_.taut_pull && options_.name.empty()) options_.name = std::string(name()) + "-slack";
}

LocalResult DeLocalReplanner::replan(const LocalProblem& problem) {
  const auto t0 = Clock::now();
  const DeLocalReplannerOptions o = scaled_counts(options_, problem.work_scale);
  LocalResult result;
  if (auto why = local_detail::invalid_problem_reason(problem)) {
    result.status = LocalStatus::InvalidProblem;
    result.reason = *why;
    result.verdict = problem.validator.validate(std::span<const Vec3>{}, std::nullopt);  // too few points: not feasible
    result.wall_time_s = seconds_since(t0);
    return result;
  }
  const bool lattice_on = o.lattice_frame_budget_fraction > 0.0;
  const bool chord_first =
      o.lattice_use == DeLatticeUse::WhenChordFails || o.lattice_use == DeLatticeUse::WhenChordFailsOrDearer;
  if (!lattice_on || chord_first) {
    // The chord frame exactly as without the lattice (the whole budget, so a replan it
    // solves is the same even when the clock stops it); the lattice search and its frame
    // with what is left, when it finds no feasible detour, or (WhenChordFailsOrDearer) the
    // lattice frame also when the lattice search's detour is cheaper than the chord's: in
    // the city the chord frame's basin is often the dearer side of a building.
    result = evolve(o, problem, DetourSearchSpace(problem, o), 0.0, t0);
    // Any time left, however little, is worth the rescue: in the city the lattice search
    // then often hands back a feasible detour, cheaper than the next attempt. Waiting for a
    // tenth of the budget instead made the city's decisions slower (p50 12 -> 19 ms over
    // 200 random events at 10 ms a call) and dearer (J +8 %).
    const bool solved = result.status == LocalStatus::Success;
    const bool search_anyway = o.lattice_use == DeLatticeUse::WhenChordFailsOrDearer;
    if (lattice_on && (!solved || search_anyway) && problem.time_budget_s - seconds_since(t0) > 0.0) {
      LocalProblem rest = problem;
      rest.time_budget_s = std::max(0.0, problem.time_budget_s - seconds_since(t0));
      const auto t1 = Clock::now();
      double lattice_s = 0.0;
      std::optional<DetourSearchSpace> lattice = make_lattice_space(rest, o, lattice_s);
      if (lattice && (!solved || lattice_detour_cost(problem, *lattice) < result.cost.total)) {
        LocalResult b = evolve(o, rest, *lattice, lattice_s, t1);
        keep_better(result, std::move(b));
      }
    }
  } else {
    double lattice_s = 0.0;
    std::optional<DetourSearchSpace> lattice = make_lattice_space(problem, o, lattice_s);
    if (!lattice) {
      result = evolve(o, problem, DetourSearchSpace(problem, o), lattice_s, t0);
    } else if (o.lattice_use == DeLatticeUse::Instead) {
      result = evolve(o, problem, *lattice, lattice_s, t0);
    } else {
      // Both frames, each with half of what is left of the budget.
      LocalProblem half = problem;
      half.time_budget_s = 0.5 * std::max(0.0, problem.time_budget_s - seconds_since(t0));
      result = evolve(o, half, DetourSearchSpace(problem, o), 0.0, Clock::now());
      keep_better(result, evolve(o, half, *lattice, 0.0, Clock::now()));
    }
  }
  if (o.taut_pull && pull_detour_taut(problem, result, deadline_after(t0, problem.time_budget_s))) {
    result.reason += ", pulled taut";
  }
  result.wall_time_s = seconds_since(t0);
  return result;
}

}  // namespace uavplan
