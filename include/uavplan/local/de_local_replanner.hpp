#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/local/differential_evolution.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"

namespace uavplan {

/// Where evolution starts (the ablation of docs/local-replanning.md, "What does the work").
enum class DeInitialPopulation {
  /// The structured shapes of DetourSearchSpace::initial_members (chord, plateaus,
  /// bumps, smooth random shapes from the seed).
  Seeded,
  /// The paper's Algorithm 1: every member uniform in the box (from the seed).
  Uniform,
};
std::string_view to_string(DeInitialPopulation start) noexcept;

/// Which frames a DE replan evolves when the lattice frame is on: the better detour of
/// two is the feasible one, then the one with the lower J.
enum class DeLatticeUse {
  Instead,         ///< the lattice frame whenever the local sparse A* finds a detour
  Beside,          ///< both frames, each with half the budget left
  WhenChordFails,  ///< the chord frame (the whole budget), then the lattice frame with what is
                   ///< left, only when the chord frame found no feasible detour
  /// As WhenChordFails, but the local sparse A* searches after every chord frame, and its
  /// frame evolves also when the chord frame's detour is dearer than A*'s own.
  WhenChordFailsOrDearer,
};

/// The lattice search of DE's rescue by default (DeLocalReplannerOptions::lattice_search):
/// 3,000 expansions of a weighted sparse A* (f = g + 2 h).
inline SparseAStarLocalReplannerOptions rescue_lattice_search() {
  SparseAStarLocalReplannerOptions o;
  o.search.heuristic_weight = 2.0;
  o.node_budget = 3'000;
  return o;
}

/// Tunables of the DE local replanner (docs/local-replanning.md). Lengths in metres.
struct DeLocalReplannerOptions {
  /// Table 1's population, SHADE's adaptive F and CR (chosen by measurement over random
  /// pop-up events, docs/local-replanning.md §4: better detours than the paper's fixed
  /// F 0.6 / CR 0.2 from fewer evaluations), and a stall stop (40 generations without a
  /// 1e-4 relative gain) so a replan ends when its best has settled. SHADE's archive and
  /// a CR history from 0.9 win the pop-up against pagmo2, but over random events no
  /// setting was chosen on their detours are dearer on average, with a heavy tail, and a
  /// few fewer are found in the city, so they are options, not the default
  /// (docs/local-replanning.md, "SHADE's archive and a high starting CR" and "The map's
  /// edge in the fitness"). The seed is taken from the LocalProblem, and so is the time
  /// budget, a safety cap only: the work of a call is bounded by counts (here at most
  /// `max_generations` generations of each evolution, so 40 + 40 x 150 = 6,040 evaluations;
  /// the polish and the lattice search below have their own), so the same problem gives
  /// the same detour on a quiet and on a loaded machine (docs/local-replanning.md, "A
  /// decision's work bounded by counts"). The mountain's pop-up settles on the stall stop
  /// at about 100 generations at the median (BM_DeReplan); the city's replans ran on to
  /// 11,560 evaluations at the median and 37,000 at most (campaign seed 1), the slowest
  /// decisions, and fewer generations cost DE its city wins (measured there).
  DeOptions de{.strategy = DeStrategy::Shade, .max_generations = 150, .stall_generations = 40};
  /// 0 = off. Otherwise an evolution that has evaluated no feasible candidate (by its
  /// coarse fitness, DetourObjective::feasible_evaluations) after this many generations
  /// ends there (DeStopReason::GaveUp), without the polish: in the city such a frame's
  /// candidates cross buildings, an evaluation costs about 15 us against 4 us for a
  /// feasible one, and the frames that found nothing were a decision's slowest work
  /// (docs/local-replanning.md, "A decision's work bounded by counts"). A count, so the
  /// same on any machine.
  std::size_t give_up_generations = 20;
  /// ... unless its best fitness still fell by more than this fraction over the last half
  /// of those generations: a frame closing on a feasible detour evolves on.
  double give_up_improvement = 0.01;
  DeInitialPopulation initial_population = DeInitialPopulation::Seeded;
  /// K intermediate waypoints, D = 2K (lateral and altitude offset each); K = 10 gives
  /// Table 1's D = 20. Fewer are used when the chord is too short for K + 1 legs of at
  /// least l_min (the along-chord spacing is fixed, so every leg is then long enough).
  std::size_t waypoints = 10;
  /// Largest lateral offset from the chord; 0 = automatic, 0.6 x chord in [1, 6] km.
  double lateral_bound_m = 0.0;
  /// Largest climb above the chord; 0 = automatic: up to the ceiling (above datum) from
  /// the lower end of the chord, otherwise 1500 m.
  double climb_bound_m = 0.0;
  /// Largest descent below the chord.
  double descent_bound_m = 500.0;
  /// Penalty per metre-equivalent of violation (see penalty_offset_m).
  double penalty_weight = 10.0;
  /// Added once to any violating candidate, so a feasible detour beats an infeasible one
  /// unless it is this much longer; 0 = automatic: the chord's length.
  double penalty_offset_m = 0.0;
  /// Metre-equivalent of one radian of turn or climb excess.
  double angle_penalty_m_per_rad = 1000.0;
  /// Sampling step of clearance, no-fly zones and an above-ground ceiling during
  /// evolution; 0 = the map's resolution. The winner is judged by the full validator at
  /// its own finer step.
  double coarse_step_m = 0.0;
  /// Step of the exposure integral during evolution; 0 = 4 x the coarse step. Threat
  /// probability varies over kilometres and costs one pow() per threat per sample, so it
  /// is the dearest term; the reported cost is always the cost model's own.
  double exposure_step_m = 0.0;
  /// Extra clearance demanded during evolution, against terrain peaking between coarse
  /// samples.
  double coarse_clearance_margin_m = 5.0;
  /// The best few members (by fitness) that the full validator judges at the end; the
  /// first it accepts wins (0 = the winner alone).
  std::size_t finalists = 8;
  /// Objective evaluations of the pattern search that polishes DE's winner (coordinate
  /// steps, halved when a sweep finds nothing); 0 = pure DE.
  std::size_t polish_evaluations = 400;
  /// Fractions of the problem's time budget: evolution stops at the first, the polish at
  /// the second; the rest is for the final validation. Safety caps far above the counts'
  /// work (a call of the defaults takes about 10-40 ms against a 1 s budget in flight):
  /// where a clock ends a stage, the result depends on the machine.
  double evolution_budget_fraction = 0.8;
  double polish_budget_fraction = 0.95;
  /// 0 = off. Otherwise, with the seeded start, the local sparse A* first gets this fraction
  /// of the time budget, and its detour (when it finds one), sampled at the encoding's
  /// stations (DetourEncoding::sample), replaces the last structured starting member.
  /// The evolution still decides: the answer is DE's, never A*'s as such.
  double sparse_astar_seed_budget_fraction = 0.0;
  /// 0 = off (the chord frame alone). Otherwise the local sparse A* gets this fraction of
  /// the time budget (of what is left, after the chord frame), and when it finds a
  /// detour DE evolves that detour's own waypoints (a lattice frame, DetourSearchSpace)
  /// as `lattice_use` says. By default the lattice frame rescues a replan whose chord
  /// frame found no feasible detour (measured over random pop-up events it then finds one
  /// wherever any replanner does, docs/local-replanning.md, "A lattice frame") or one
  /// dearer than the lattice search's: with the pull below, that is what makes DE beat
  /// the local sparse A* on 98 % of the city's solvable events instead of 90 %, for less
  /// work than both frames always (docs/local-replanning.md, "Pulled taut").
  double lattice_frame_budget_fraction = 0.3;
  DeLatticeUse lattice_use = DeLatticeUse::WhenChordFailsOrDearer;
  /// The local sparse A* whose detour the lattice frame (and the A* seeding above) starts
  /// from; its own options, so that it may search otherwise than the Table 2 baseline.
  /// Its node budget (expansions, over its retries) is what bounds it, not the fractions
  /// above: with the baseline's 2,000,000 a search that found no way round ran until the
  /// clock cut it (0.3 of the budget left), so its answer, and the evolution after, moved
  /// with the machine's load (issue 34: the demo's detour under eight busy loops). An
  /// expansion costs about 7-12 us in the city, so a decision affords a few thousand; the
  /// search is weighted (f = g + 2 h): it reaches a way round within them where plain A*
  /// needed 10,000-20,000, and evolution and the pull then straighten what the weight
  /// costs (docs/local-replanning.md, "A decision's work bounded by counts").
  SparseAStarLocalReplannerOptions lattice_search = rescue_lattice_search();
  /// DE's certified detour pulled taut afterwards with the global planners' shortcut and
  /// waypoint relaxation (taut_detour.hpp), in what is left of the time budget; kept only
  /// when the validator certifies the joined detour and its J is lower, otherwise DE's
  /// answer stands. A lattice frame's detour keeps the zig-zag of the lattice's headings
  /// that evolution cannot straighten; measured over random pop-up events the pull turns
  /// most of the city's ties with the local sparse A* into wins (docs/local-replanning.md,
  /// "Pulled taut").
  bool taut_pull = true;
  /// The name the replanner reports; empty = the one its lattice settings give (name()).
  /// Set by paper_de_options, whose configurations the lattice settings cannot tell apart.
  std::string name;
};

/// Our additions to the paper's DE (docs/results.md, "Table 2"), each of which can be put
/// back alone into Algorithm 1 to measure what it buys; all of them together are the
/// default replanner `de`.
struct DeAdditions {
  bool seeding = false;    ///< "+seed": the structured start instead of the uniform one
  bool polish = false;     ///< "+polish": the pattern search on the winner
  bool shade = false;      ///< "+shade": SHADE's adaptive F and CR instead of rand/1/bin
  bool rescue = false;     ///< "+rescue": the lattice frame when the chord frame fails or is dearer
  bool finalists = false;  ///< "+finalists": the validator judges the 8 fittest, not the best alone
  bool stall = false;      ///< "+stall": our stops: 40 generations without a 1e-4 gain, the
                           ///< count of generations, a frame with nothing feasible given up
  bool taut = false;       ///< "+taut": the certified detour pulled taut (taut_pull)
};

/// The paper's DE (Algorithm 1 with Table 1: uniform start, DE/rand/1/bin, NP 40, F 0.6,
/// CR 0.2, D 20 = 10 waypoints, the spread stop at epsilon 0.01 and 20,000 generations),
/// the best member alone judged by the validator, its detour as evolution left it, with
/// `additions` put back. Its name is "de-paper" followed by "+seed", "+polish", ... for
/// each addition, in that order.
DeLocalReplannerOptions paper_de_options(DeAdditions additions = {});

/// The additions a name "de-paper[+seed][+polish][+shade][+rescue][+finalists][+stall][+taut]"
/// spells (any order, each at most once); nullopt for any other name.
std::optional<DeAdditions> parse_paper_de_name(std::string_view name);

/// Local replanning by differential evolution (SPEC §7): the detour from local_start to
/// local_goal is K waypoints at fixed, even stations along the start-goal chord, each
/// moved sideways (horizontal normal of the chord) and vertically from the chord. The
/// fitness is J (eq. 13) of the detour plus penalties for every §4 violation, the join
/// turns at both ends included. Only a detour the TrajectoryValidator accepts (judging
/// approach_from + detour + depart_to) is returned as Success.
class DeLocalReplanner final : public LocalReplanner {
 public:
  explicit DeLocalReplanner(DeLocalReplannerOptions options = {});

  std::string_view name() const override {
    if (!options_.name.empty()) return options_.name;
    // Each configuration the CLI offers reports its own name (make_local_replanner); the
    // lattice frame alone is not offered there, and must not pass for one that is.
    if (!(options_.lattice_frame_budget_fraction > 0.0)) return "de-chord";
    switch (options_.lattice_use) {
      case DeLatticeUse::WhenChordFailsOrDearer: return "de";
      case DeLatticeUse::WhenChordFails: return "de-when-chord-fails";
      case DeLatticeUse::Beside: return "de-lattice";
      case DeLatticeUse::Instead: return "de-lattice-only";
    }
    return "de";
  }
  LocalResult replan(const LocalProblem& problem) override;

  const DeLocalReplannerOptions& options() const noexcept { return options_; }

 private:
  DeLocalReplannerOptions options_;
};

}  // namespace uavplan
