// `uavplan bench peers`: the command line. What it runs is in bench_peers.hpp.
#include <memory>

#include "bench_peers.hpp"
#include "command.hpp"
#include "scenario_argument.hpp"

namespace uavplan::cli {

void add_bench_command(CLI::App& app, CommandContext& context) {
  auto* bench = app.add_subcommand("bench", "benchmarks against peer libraries");
  bench->require_subcommand(1);
  auto args = std::make_shared<PeersArgs>();
  auto* cmd = bench->add_subcommand(
      "peers",
      "improved sparse A* against OMPL RRT*, Informed RRT*, BIT*, RRTConnect, and DE against pagmo2 DE, "
      "SaDE, de1220, CMA-ES, PSO on the same problem; every peer path judged by our validator "
      "(needs a build with -DUAVPLAN_WITH_PEERS=ON)");
  cmd->add_option("SCENARIO", args->scenario, scenario_argument_help);
  cmd->add_option("--budgets", args->budgets, "wall-clock budgets of the OMPL planners, seconds (default 0.01,0.1,1)")
      ->delimiter(',');
  cmd->add_option("--seed", args->seed,
                  "seed of OMPL, pagmo, the flight and the random pairs (default: the scenario's)");
  cmd->add_option("--json", args->json, "also write the results as JSON to this file");
  cmd->add_option("--pairs", args->pairs,
                  "plan N seeded random start/goal pairs over the scenario's map instead of its own pair "
                  "(global planners only, --pair-budget instead of --budgets; ours gets at least 60 s); "
                  "prints the median and worst ratio of J");
  cmd->add_option("--pair-budget", args->pair_budget_s,
                  "with --pairs: each OMPL planner's budget per pair, seconds (default 1)");
  cmd->add_option("--only-pair", args->only_pair,
                  "with --pairs N: plan only pair K (counted from 0) of the N drawn, e.g. to run it again");
  cmd->add_option("--local-seeds", args->local_seeds,
                  "run the local comparison for N seeds (--seed, --seed + 1, ...) and print, per optimiser, "
                  "the feasible count, the median J and how often ours was cheaper (default 1)");
  cmd->add_option("--de-tolerance", args->de_tolerance,
                  "our DE's spread stop in the local comparison (the replanner's default otherwise)");
  cmd->add_option("--de-archive", args->de_archive, "our DE with (1) or without (0) SHADE's archive");
  cmd->add_option("--de-memory-cr", args->de_memory_cr, "where our DE's SHADE CR history starts, in [0, 1]");
  cmd->add_option("--de-give-up", args->de_give_up,
                  "generations after which our DE gives a frame with nothing feasible up in the local "
                  "comparison (0: never; the replanner's default otherwise)");
  cmd->add_option("--taut-pull", args->taut_pull,
                  "who pulls a certified detour taut in the local comparison: ours (default, as our DE "
                  "does), all (every pagmo2 result too) or none (nothing beyond the equal evaluations)");
  cmd->callback([args, &context] { context.exit_code = run_bench_peers(*args, context.arguments); });
}

}  // namespace uavplan::cli
