#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "uavplan/core/stop_token.hpp"

namespace uavplan {

/// How trials are made (docs/local-replanning.md, "Variants").
enum class DeStrategy {
  /// The paper's DE/rand/1/bin with the fixed F and CR below (eqs. 16-18, Algorithm 1).
  RandOneBin,
  /// jDE (Brest et al. 2006): rand/1/bin where every member carries its own F and CR;
  /// a trial redraws them with probability 0.1 each (F in [0.1, 1], CR in [0, 1]) and the
  /// member keeps the trial's values when the trial wins. scale_factor and crossover_rate
  /// are the members' starting values.
  JDE,
  /// SHADE (Tanabe & Fukunaga 2013): current-to-pbest/1/bin (p = 0.1 of the population),
  /// F and CR drawn around a success history of `population` slots (Cauchy / normal,
  /// scale 0.1), updated after each generation from the improvement-weighted (Lehmer)
  /// means of the winning trials' values; the external archive when DeOptions::archive.
  Shade,
};
std::string_view to_string(DeStrategy strategy) noexcept;

/// Parameters of DE/rand/1/bin (SPEC §7, eqs. 16-18). Defaults are the paper's Table 1;
/// the dimension D is the number of bounds given to the optimiser (Table 1's D = 20 is the
/// local replanner's default encoding).
struct DeOptions {
  std::size_t population = 40;  ///< NP, at least 4 (rand/1 needs three others)
  double scale_factor = 0.6;    ///< F of eq. 16
  double crossover_rate = 0.2;  ///< CR of eq. 17
  DeStrategy strategy = DeStrategy::RandOneBin;
  /// Convergence (Table 1's error target epsilon): the population has converged when
  /// std(costs) <= tolerance * max(|mean(costs)|, convergence_floor). The paper's own
  /// rule, |f(best)| >= epsilon "or" t <= T, is garbled (it never stops while t <= T and
  /// assumes a known optimum of 0), so a relative spread of the population's costs is used.
  double tolerance = 0.01;
  /// Scale under which the convergence test becomes absolute, for objectives whose
  /// optimum is near 0 (std(costs) <= tolerance * floor).
  double convergence_floor = 1e-12;
  std::size_t max_generations = 20'000;
  /// Stall stop (not in the paper; 0 = off): stop when the best cost has not improved by
  /// more than stall_improvement x max(|best|, convergence_floor) for this many
  /// generations. Real-time callers use it: the spread test above can take far longer
  /// than the best needs to settle.
  std::size_t stall_generations = 0;
  double stall_improvement = 1e-4;
  /// SHADE only: the external archive of Tanabe & Fukunaga. A parent that a strictly
  /// better trial replaces is kept (up to `population` of them; when full, a random one
  /// makes room), and the second member of the difference vector is drawn from the
  /// population and the archive together. It keeps the spread a greedy selection removes.
  /// Like selection here (asynchronous, docs/local-replanning.md §1), the archive changes
  /// at once, not at the end of a generation.
  bool archive = false;
  /// SHADE only: where the success history of F and CR starts (Tanabe & Fukunaga: 0.5
  /// both). A history slot moves only when a generation has winners, so the start is
  /// what the first generations draw around.
  double shade_memory_f = 0.5;
  double shade_memory_cr = 0.5;
  /// Wall-clock budget in seconds; infinity = none. Checked after every trial evaluation
  /// once the initial population is evaluated (that is always done in full).
  double time_budget_s = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
  /// Polled with the clock; a request ends the run as TimeBudget.
  StopToken stop{};
  /// The caller's reason to stop (not in the paper; empty = none): asked after every
  /// completed generation with the number completed; true ends the run as GaveUp. A count
  /// the objective keeps, not the clock, so the run stays the same on any machine (the DE
  /// replanner gives up a frame in which no candidate has been feasible).
  using GiveUp = std::function<bool(std::size_t generations)>;
  GiveUp give_up{};
};

enum class DeStopReason { Converged, Stalled, GenerationLimit, TimeBudget, GaveUp };
std::string_view to_string(DeStopReason reason) noexcept;

struct DeResult {
  std::vector<double> best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::size_t generations = 0;  ///< completed generations
  std::size_t evaluations = 0;  ///< objective calls, the initial population included
  DeStopReason stop_reason = DeStopReason::GenerationLimit;
  double wall_time_s = 0.0;
  /// The final population (population x D, row-major); costs[i] is member i's cost.
  std::vector<double> population;
  std::vector<double> costs;
};

/// The uniform mappings of a 64-bit Mersenne Twister used by the optimiser, spelled out
/// here because std::uniform_real_distribution and std::uniform_int_distribution differ
/// between standard libraries: the same seed gives the same search everywhere.
class DeRandom {
 public:
  explicit DeRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() noexcept { return double(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n >= 1, without modulo bias (rejection).
  std::size_t below(std::size_t n) noexcept;
  /// Normal(mean, sd), Box-Muller from two uniform draws.
  double normal(double mean, double sd) noexcept;
  /// Cauchy(location, scale) from one uniform draw.
  double cauchy(double location, double scale) noexcept;

 private:
  std::mt19937_64 engine_;
};

/// DE/rand/1/bin over a box-bounded objective (SPEC §7, Algorithm 1): initial members
/// uniform in the box (or given), mutation V = X_p1 + F (X_p2 - X_p3) with p1, p2, p3
/// distinct and != i (SHADE's own mutation and draws: DeStrategy::Shade, DeOptions::archive),
/// binomial crossover with rate CR and one forced index, greedy selection (the trial
/// replaces its parent when f(trial) <= f(parent)). A mutant component outside [lo, hi]
/// bounces back: it is redrawn uniformly between the bound it crossed and the base
/// vector's component (which is inside), so the search stays in the box without piling
/// members onto its faces. NaN costs count as +infinity.
/// Stops on convergence, the generation limit, the caller's give_up or the time budget,
/// whichever comes first.
/// The generation loop does not allocate. Deterministic under a seed (time budget aside).
class DifferentialEvolution {
 public:
  using Objective = std::function<double(std::span<const double>)>;
  /// An objective that may stop early: when it can prove f(x) > cutoff it may return any
  /// value > cutoff (the trial loses to its parent either way). The cutoff is the
  /// parent's cost, +infinity while the initial population is evaluated.
  using BoundedObjective = std::function<double(std::span<const double>, double cutoff)>;

  /// Throws std::invalid_argument on empty or mismatched bounds, lower > upper,
  /// non-finite bounds, population < 4, F outside (0, 2], CR outside [0, 1], SHADE's
  /// starting F outside (0, 1] or CR outside [0, 1].
  DifferentialEvolution(std::vector<double> lower, std::vector<double> upper, DeOptions options = {});

  std::size_t dimension() const noexcept { return lower_.size(); }
  const DeOptions& options() const noexcept { return options_; }

  /// Minimise f. initial: up to `population` members (each of size D, clamped into the
  /// box) that replace the first uniform ones; the rest are uniform in the box.
  DeResult minimise(const Objective& f, std::span<const std::vector<double>> initial = {});
  DeResult minimise(const BoundedObjective& f, std::span<const std::vector<double>> initial = {});

 private:
  struct Control {
    double f;
    double cr;
  };
  Control control(DeRandom& rng, std::size_t i) const noexcept;
  /// Writes member i's trial into trial_.
  void make_trial(DeRandom& rng, std::size_t i, const Control& c, std::size_t pbest) noexcept;
  /// SHADE with the archive: keeps member i (about to be replaced) in the archive.
  void archive_parent(DeRandom& rng, std::size_t i) noexcept;
  /// SHADE: writes this generation's successes into history slot `slot`; false if none.
  bool update_history(std::size_t slot) noexcept;

  std::vector<double> lower_;
  std::vector<double> upper_;
  DeOptions options_;
  // Working storage, reused across calls.
  std::vector<double> members_;
  std::vector<double> costs_;
  std::vector<double> trial_;
  // Per-member control parameters (jDE, SHADE) and SHADE's history and successes.
  std::vector<double> member_f_;
  std::vector<double> member_cr_;
  std::vector<double> history_f_;
  std::vector<double> history_cr_;
  std::vector<double> success_f_;
  std::vector<double> success_cr_;
  std::vector<double> success_gain_;
  std::vector<std::size_t> ranked_;
  // SHADE's archive: archived_ parents of dimension D, row-major.
  std::vector<double> archive_;
  std::size_t archived_ = 0;
};

}  // namespace uavplan
