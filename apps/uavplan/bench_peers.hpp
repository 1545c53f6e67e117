#pragma once
// `uavplan bench peers`: its options, and the function that runs it. The command line is
// defined in bench_command.cpp (with the other commands, in the CLI's one unity batch);
// the run is peers_command.cpp with UAVPLAN_WITH_PEERS and bench_peers_unavailable.cpp
// without. Neither includes CLI11, so switching the peers on or off compiles one small
// file again, not the whole batch.
#include <cstddef>
#include <cstdint>
#include <optional>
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
};

/// Runs the comparison and returns the exit code.
int run_bench_peers(PeersArgs args);

}  // namespace uavplan::cli
