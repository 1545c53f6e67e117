// The DE ablation over many random pop-up events (docs/local-replanning.md, "What does
// the work"): the reference of a paper scene is planned once with improved sparse A*;
// campaign events (sim/campaign.hpp, seed 1 or --seed) are flown one at a time until the first
// local problem the replanning state machine poses, exactly as `uavplan run` poses it;
// every DE variant and the sparse-A* local replanner then solve that same problem.
// Prints one markdown row per variant: feasible detours, wins against sparse A* on J, the
// J ratio, evaluations and CPU time per replan.
//
//   uavplan_de_events [scenario.yaml] [--events N] [--seed S] [--variants a,b,...] [--per-problem]
//
// --seed draws other events (and flies event e with seed S + e): problems no variant was
// chosen on, to see whether a choice holds beyond the events it was made on.
// --per-problem also prints, for each problem, its chord and every row's verdict, J (every
// digit, so that bench/tools/de_events_cascade.py counts wins as the table does),
// waypoints and violation kinds (what a replanner fails on).
//
// Without a scenario: the built-in paper mountain. Every replanner gets a 60 s budget, so
// each stops on its own rule (stall, generation limit, polish count) and the table is the
// same on any machine for a build; the times are CPU times.
#include <algorithm>
#include <atomic>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/cost/cost_comparison.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/campaign.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace {

using namespace uavplan;

/// The first local problem of one flight, with a copy of the map as it was then.
class CapturedProblem {
 public:
  CapturedProblem(const LocalProblem& seen, const EquivalentDigitalMap& map_then)
      : map_(map_then),
        vehicle_(seen.vehicle),
        validator_(map_, vehicle_, ValidatorOptions{seen.validator.path_model()}),
        cost_(map_, seen.cost.weights()),
        seen_(seen) {}
  LocalProblem problem() const {
    return LocalProblem{map_,
                        vehicle_,
                        validator_,
                        cost_,
                        seen_.approach_from,
                        seen_.local_start,
                        seen_.local_goal,
                        seen_.depart_to,
                        seen_.max_length_m,
                        seen_.time_budget_s,
                        seen_.seed,
                        seen_.window_scale};
  }

 private:
  struct Geometry {
    explicit Geometry(const LocalProblem& p)
        : approach_from(p.approach_from),
          local_start(p.local_start),
          local_goal(p.local_goal),
          depart_to(p.depart_to),
          max_length_m(p.max_length_m),
          time_budget_s(p.time_budget_s),
          seed(p.seed),
          window_scale(p.window_scale) {}
    Vec3 approach_from, local_start, local_goal, depart_to;
    double max_length_m, time_budget_s;
    std::uint64_t seed;
    double window_scale;
  };
  EquivalentDigitalMap map_;
  VehicleLimits vehicle_;
  TrajectoryValidator validator_;
  CostModel cost_;
  Geometry seen_;
};

/// Keeps the first problem it is asked and stops the flight there.
class Recorder final : public LocalReplanner {
 public:
  explicit Recorder(std::atomic<int>& stop) : stop_(stop) {}
  std::string_view name() const override { return "recorder"; }
  LocalResult replan(const LocalProblem& p) override {
    if (!first_) {
      first_ = std::make_unique<CapturedProblem>(p, dynamic_cast<const EquivalentDigitalMap&>(p.map));
      stop_.store(1);
    }
    LocalResult r;
    r.status = LocalStatus::Budget;
    return r;
  }
  std::unique_ptr<CapturedProblem> take() { return std::move(first_); }

 private:
  std::atomic<int>& stop_;
  std::unique_ptr<CapturedProblem> first_;
};

struct Variant {
  std::string name;
  DeLocalReplannerOptions options;
};

DeLocalReplannerOptions make(DeInitialPopulation start, DeStrategy strategy, bool generations, bool polish,
                             std::size_t stall = 40) {
  DeLocalReplannerOptions o;
  // The chord frame alone: these rows are the ablation of the paper's encoding (the
  // replanner's default adds the lattice rescue: row "default").
  o.lattice_frame_budget_fraction = 0.0;
  o.initial_population = start;
  // The engine's Table 1 settings with the strategy and the stall stop named here, not
  // whatever the replanner's default DE is, so these rows stay what the tables measured.
  o.de = DeOptions{.strategy = strategy, .stall_generations = stall};
  if (!generations) o.de.max_generations = 0;
  if (!polish) o.polish_evaluations = 0;
  o.taut_pull = false;  // the encoding's rows, before the pull existed
  return o;
}

/// The replanner's default (lattice rescue included) with its DE changed: CR history from
/// `memory_cr`, the spread stop, SHADE's archive (docs/local-replanning.md, "SHADE's
/// archive and a high starting CR"; with 0.5, 0.01 and no archive it is the default).
DeLocalReplannerOptions default_with(double memory_cr, double tolerance, bool archive) {
  DeLocalReplannerOptions o;
  o.de = DeOptions{.strategy = DeStrategy::Shade,
                   .tolerance = tolerance,
                   .stall_generations = 40,
                   .archive = archive,
                   .shade_memory_cr = memory_cr};
  return o;
}

std::vector<Variant> all_variants() {
  using S = DeStrategy;
  using P = DeInitialPopulation;
  return {
      {"default", DeLocalReplannerOptions{}},
      // Issue 34, the city's ties: the default without the pull of its detour (taut_pull,
      // docs/local-replanning.md "Pulled taut"), the rescue on failure alone with and
      // without it, and both frames always.
      {"default-slack",
       [] {
         DeLocalReplannerOptions o;
         o.taut_pull = false;
         return o;
       }()},
      {"de-lattice",
       [] {
         DeLocalReplannerOptions o;
         o.lattice_use = DeLatticeUse::Beside;
         return o;
       }()},
      {"when-chord-fails",
       [] {
         DeLocalReplannerOptions o;
         o.lattice_use = DeLatticeUse::WhenChordFails;
         return o;
       }()},
      {"when-chord-fails-slack",  // the default before issue 34's decision 2
       [] {
         DeLocalReplannerOptions o;
         o.lattice_use = DeLatticeUse::WhenChordFails;
         o.taut_pull = false;
         return o;
       }()},
      {"de-lattice-margin0-slack",
       [] {
         DeLocalReplannerOptions o;
         o.coarse_clearance_margin_m = 0.0;
         o.lattice_use = DeLatticeUse::Beside;
         o.taut_pull = false;
         return o;
       }()},
      {"cr9-spread1e-4-archive", default_with(0.9, 1e-4, true)},
      {"cr9-spread1e-4", default_with(0.9, 1e-4, false)},
      {"margin0",
       [] {
         DeLocalReplannerOptions o;
         o.coarse_clearance_margin_m = 0.0;
         return o;
       }()},
      {"margin2",
       [] {
         DeLocalReplannerOptions o;
         o.coarse_clearance_margin_m = 2.0;
         return o;
       }()},
      {"de-lattice-margin0",
       [] {
         DeLocalReplannerOptions o;
         o.coarse_clearance_margin_m = 0.0;
         o.lattice_use = DeLatticeUse::Beside;
         return o;
       }()},
      {"rescue-cost-to-go",
       [] {
         DeLocalReplannerOptions o;
         o.lattice_search.search.obstacle_aware_heuristic = true;
         return o;
       }()},
      {"rescue-cost-to-go-w11",
       [] {
         DeLocalReplannerOptions o;
         o.lattice_search.search.obstacle_aware_heuristic = true;
         o.lattice_search.search.heuristic_weight = 1.1;
         return o;
       }()},
      {"de-lattice-cost-to-go",
       [] {
         DeLocalReplannerOptions o;
         o.lattice_search.search.obstacle_aware_heuristic = true;
         o.lattice_use = DeLatticeUse::Beside;
         return o;
       }()},
      {"cr9-spread1e-4-archive-chord",
       [] {
         DeLocalReplannerOptions o = default_with(0.9, 1e-4, true);
         o.lattice_frame_budget_fraction = 0.0;
         return o;
       }()},
      {"cr7-spread1e-4", default_with(0.7, 1e-4, false)},
      {"cr7-spread1e-4-archive", default_with(0.7, 1e-4, true)},
      {"paper", make(P::Uniform, S::RandOneBin, true, false)},
      {"seeding-only", make(P::Seeded, S::RandOneBin, false, true)},
      {"de-only", make(P::Uniform, S::RandOneBin, true, true)},
      {"both", make(P::Seeded, S::RandOneBin, true, true)},
      {"both-no-polish", make(P::Seeded, S::RandOneBin, true, false)},
      {"jde-de-only", make(P::Uniform, S::JDE, true, true)},
      {"jde-both", make(P::Seeded, S::JDE, true, true)},
      {"shade-de-only", make(P::Uniform, S::Shade, true, true)},
      {"shade-both", make(P::Seeded, S::Shade, true, true)},
      {"both-stall10", make(P::Seeded, S::RandOneBin, true, true, 10)},
      {"jde-both-stall10", make(P::Seeded, S::JDE, true, true, 10)},
      {"shade-both-stall10", make(P::Seeded, S::Shade, true, true, 10)},
      {"shade-both-stall20", make(P::Seeded, S::Shade, true, true, 20)},
      {"shade-both-k20",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.waypoints = 20;
         return o;
       }()},
      {"shade-both-k30",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.waypoints = 30;
         return o;
       }()},
      {"shade-lattice",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.lattice_frame_budget_fraction = 0.3;
         o.lattice_use = DeLatticeUse::Instead;
         return o;
       }()},
      {"shade-lattice-and-chord",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.lattice_frame_budget_fraction = 0.3;
         o.lattice_use = DeLatticeUse::Beside;
         return o;
       }()},
      {"shade-chord-then-lattice",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.lattice_frame_budget_fraction = 0.3;
         o.lattice_use = DeLatticeUse::WhenChordFails;
         return o;
       }()},
      {"lattice-seeding-only",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, false, true);
         o.lattice_frame_budget_fraction = 0.3;
         o.lattice_use = DeLatticeUse::Instead;
         return o;
       }()},
      {"shade-astar-seed",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, true, true);
         o.sparse_astar_seed_budget_fraction = 0.3;
         return o;
       }()},
      {"astar-seed-only",
       [] {
         DeLocalReplannerOptions o = make(P::Seeded, S::Shade, false, true);
         o.sparse_astar_seed_budget_fraction = 0.3;
         return o;
       }()},
  };
}

struct Outcome {
  bool feasible = false;
  double j = 0.0;
  double ms = 0.0;
  double evaluations = 0.0;
  std::size_t waypoints = 0;
  std::string violations;  ///< the verdict's kinds, for --per-problem
};

/// CPU time of this thread, milliseconds: the machine the tables were measured on is
/// shared, and wall time there measures the other users' load.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

Outcome solve(LocalReplanner& r, LocalProblem p) {
  // A budget that never binds: every replanner stops on its own rule, so the table does
  // not depend on the machine's load.
  p.time_budget_s = 60.0;
  const double t0 = thread_cpu_ms();
  const LocalResult res = r.replan(p);
  Outcome o;
  o.ms = thread_cpu_ms() - t0;
  o.feasible = res.status == LocalStatus::Success;
  o.j = res.cost.total;
  o.evaluations = double(res.evaluations);
  o.waypoints = res.detour.size();
  for (const Violation& v : res.verdict.violations) {
    const std::string kind(to_string(v.kind));
    if (o.violations.find(kind) == std::string::npos) o.violations += (o.violations.empty() ? "" : "+") + kind;
  }
  return o;
}

}  // namespace

int run(int argc, char** argv) {
  std::string scenario_path;
  std::size_t wanted = 200;
  std::string only;
  bool per_problem = false;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: uavplan_de_events [scenario.yaml] [--events N] [--seed S] [--variants a,b,...] "
          "[--per-problem]\n");
      return 0;
    }
    if (a == "--events" && i + 1 < argc) {
      char* end = nullptr;
      wanted = std::size_t(std::strtoul(argv[++i], &end, 10));
      if (*end != '\0' || wanted == 0 || wanted > 100000) {
        std::fprintf(stderr, "uavplan_de_events: --events must be a whole number in [1, 100000]\n");
        return 2;
      }
    } else if (a == "--seed" && i + 1 < argc) {
      char* end = nullptr;
      seed = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0' || seed == 0 || seed > 1'000'000'000) {
        std::fprintf(stderr, "uavplan_de_events: --seed must be a whole number in [1, 1e9]\n");
        return 2;
      }
    } else if (a == "--per-problem") {
      per_problem = true;
    } else if (a == "--variants" && i + 1 < argc) {
      only = "," + std::string(argv[++i]) + ",";
    } else if (a.starts_with("-")) {
      std::fprintf(stderr, "uavplan_de_events: unknown option %s (see --help)\n", argv[i]);
      return 2;
    } else {
      scenario_path = std::string(a);
    }
  }
  const Scenario scenario = scenario_path.empty() ? builtin_paper_mountain() : load_scenario_file(scenario_path);
  const EquivalentDigitalMap map = planning_map(scenario);
  const MissionConfig config;
  const PlanResult reference = plan_reference(scenario, map, config);
  if (!reference.feasible()) {
    std::fprintf(stderr, "%s: no feasible reference: %s\n", scenario.name.c_str(), reference.reason.c_str());
    return 1;
  }
  // Three times the wanted number are drawn: an event that never touches the plan poses no problem.
  const std::vector<PopUpEvent> events =
      draw_campaign_events(scenario, reference.trajectory.points, 3 * wanted, seed, campaign_kind_of(scenario));

  std::vector<Variant> variants;
  for (Variant& v : all_variants()) {
    if (only.empty() || only.find("," + v.name + ",") != std::string::npos) variants.push_back(std::move(v));
  }
  SparseAStarLocalReplanner astar;
  std::vector<Outcome> astar_out;
  // The seeds-and-polish answer of each problem, for "does the evolution add anything".
  const DeLocalReplannerOptions seeding_only = make(DeInitialPopulation::Seeded, DeStrategy::RandOneBin, false, true);
  std::vector<Outcome> seeding;
  std::vector<std::vector<Outcome>> out(variants.size());
  std::size_t flown = 0;
  std::size_t solvable = 0;  // problems where some replanner found a feasible detour
  const auto print_table = [&] {
    const std::size_t n = astar_out.size();
    std::printf(
        "%s: %zu local problems from %zu events flown (campaign seed %llu); %zu have a feasible detour "
        "from some replanner\n\n",
        scenario.name.c_str(), n, flown, static_cast<unsigned long long>(seed), solvable);
    std::printf(
        "| replanner | feasible | beats A* on J | A* only feasible | J / J_A* (median, both feasible) "
        "| J / J_A* (mean) | better / worse than seeding-only | J / J_seeding (mean) | evaluations p50 "
        "| CPU ms p50 | CPU ms p99 |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    std::vector<double> ams;
    std::size_t afeas = 0;
    for (const Outcome& a : astar_out) {
      ams.push_back(a.ms);
      afeas += a.feasible;
    }
    std::printf("| sparse-astar | %zu | | | | | | | | %.1f | %.1f |\n", afeas, nearest_rank_quantile(ams, 0.5),
                nearest_rank_quantile(ams, 0.99));
    for (std::size_t v = 0; v < variants.size(); ++v) {
      std::size_t feasible = 0, wins = 0, astar_only = 0, better = 0, worse = 0, both_seeded = 0;
      std::vector<double> ratio, ms, evals;
      double ratio_sum = 0.0, seeded_sum = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const Outcome& d = out[v][k];
        const Outcome& a = astar_out[k];
        feasible += d.feasible;
        ms.push_back(d.ms);
        evals.push_back(d.evaluations);
        // A win: a feasible detour, and either A* has none or DE's J is lower by more than
        // rounding (a lattice frame that gives back A*'s own detour is a tie).
        wins += d.feasible && (!a.feasible || cheaper_beyond_rounding(d.j, a.j));
        astar_only += a.feasible && !d.feasible;
        const Outcome& z = seeding[k];
        // Better: feasible where seeding-only is not, or cheaper by more than 0.01 %.
        better += d.feasible && (!z.feasible || d.j < z.j * (1.0 - 1e-4));
        worse += z.feasible && (!d.feasible || d.j > z.j * (1.0 + 1e-4));
        if (d.feasible && z.feasible) {
          seeded_sum += d.j / z.j;
          ++both_seeded;
        }
        if (d.feasible && a.feasible) {
          ratio.push_back(d.j / a.j);
          ratio_sum += d.j / a.j;
        }
      }
      std::printf("| %s | %zu | %zu (%.1f %%) | %zu | %.4f | %.4f | %zu / %zu | %.4f | %.0f | %.1f | %.1f |\n",
                  variants[v].name.c_str(), feasible, wins, 100.0 * double(wins) / double(n), astar_only,
                  nearest_rank_quantile(ratio, 0.5), ratio_sum / double(std::max<std::size_t>(1, ratio.size())), better,
                  worse, seeded_sum / double(std::max<std::size_t>(1, both_seeded)), nearest_rank_quantile(evals, 0.5),
                  nearest_rank_quantile(ms, 0.5), nearest_rank_quantile(ms, 0.99));
    }
    std::fflush(stdout);
  };
  for (std::size_t e = 0; e < events.size() && astar_out.size() < wanted; ++e) {
    std::atomic<int> stop{0};
    SimulationOptions sim;
    sim.stop = StopToken(&stop);
    const FlightSimulator simulator(map, scenario.vehicle, scenario.cost, sim);
    Recorder recorder(stop);
    const std::vector<PopUpEvent> one{events[e]};
    (void)simulator.run(reference.trajectory.points, one, &recorder, nullptr, seed + e);
    ++flown;
    const std::unique_ptr<CapturedProblem> captured = recorder.take();
    if (!captured) continue;
    const LocalProblem p = captured->problem();
    astar_out.push_back(solve(astar, p));
    {
      DeLocalReplanner de(seeding_only);
      seeding.push_back(solve(de, p));
    }
    bool any = astar_out.back().feasible || seeding.back().feasible;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      DeLocalReplanner de(variants[v].options);
      out[v].push_back(solve(de, p));
      any |= out[v].back().feasible;
    }
    solvable += any;
    if (per_problem) {
      auto show = [](const char* name, const Outcome& o) {
        std::printf("  %s: %s J %.17g, %zu points, %.1f ms%s%s\n", name, o.feasible ? "feasible" : "infeasible", o.j,
                    o.waypoints, o.ms, o.violations.empty() ? "" : ", ", o.violations.c_str());
      };
      std::printf("problem %zu: chord %.0f m, max length %.0f m%s%s\n", astar_out.size(),
                  (p.local_goal - p.local_start).norm(), p.max_length_m,
                  p.validator.point_ok(p.local_start) ? "" : ", local_start breaks a rule",
                  p.validator.point_ok(p.local_goal) ? "" : ", local_goal breaks a rule");
      show("sparse-astar", astar_out.back());
      show("seeding-only", seeding.back());
      for (std::size_t v = 0; v < variants.size(); ++v) show(variants[v].name.c_str(), out[v].back());
    }
    std::fprintf(stderr, "\r%zu problems", astar_out.size());
    if (astar_out.size() % 25 == 0 && astar_out.size() < wanted) print_table();  // partial tables
  }

  print_table();
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const uavplan::InputError& e) {
    std::fprintf(stderr, "uavplan_de_events: %s\n", e.what());
    return 2;
  }
}
