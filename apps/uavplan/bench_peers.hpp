#pragma once
// `uavplan bench peers`: its options, and the function that runs it. The command line is
// defined in bench_command.cpp (with the other commands, in the CLI's one unity batch);
// the run is peers_command.cpp in uavplan-peers (built with UAVPLAN_WITH_PEERS),
// bench_peers_exec.cpp in uavplan of that build (it runs uavplan-peers in its place), and
// bench_peers_unavailable.cpp without the peers. None includes CLI11, so switching the
// peers on or off compiles one small file again, not the whole batch.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace uavplan::cli {

struct PeersArgs {
  std::string scenario;
  std::vector<double> budgets{0.01, 0.1, 1.0};
  std::optional<std::uint64_t> seed;
  std::string json;
  /// With pairs > 0: random start/goal pairs instead of the scenario's own (no local part).
  std::size_t pairs = 0;
  double pair_budget_s = 1.0;
  /// With pairs: plan only pair K (from 0) of the N drawn, to see how a peer's anytime path
  /// on one pair varies from run to run.
  std::optional<std::size_t> only_pair;
  /// The local comparison on this many seeds (seed, seed + 1, ...): one seed is one draw of
  /// each stochastic optimiser, so the medians and win counts over several are the result.
  std::size_t local_seeds = 1;
  /// Our DE's engine settings in the local comparison, when given (the replanner's
  /// defaults otherwise): how docs/local-replanning.md compared the variants.
  std::optional<double> de_tolerance;
  std::optional<bool> de_archive;
  std::optional<double> de_memory_cr;
  /// Generations after which our DE gives a frame with nothing feasible up (0: never): the
  /// replanner's budget rule, which the chord-frame comparison can switch off to compare
  /// the optimisers alone.
  std::optional<std::size_t> de_give_up;
  /// Who pulls a certified detour taut in the local comparison: "ours" (the replanner's
  /// default; the peers' answers as they are), "all" (every peer's too, by the same step)
  /// or "none" (nothing beyond the evaluations): the pull is work outside the count.
  std::optional<std::string> taut_pull;
};

/// Runs the comparison and returns the exit code. command_line: the program's argv.
int run_bench_peers(PeersArgs args, std::span<char* const> command_line);

}  // namespace uavplan::cli
