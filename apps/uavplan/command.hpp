#pragma once
// Each subcommand lives in its own file and registers itself on the root app through one
// add_*_command function. A command's callback stores its exit status in `exit_code`;
// InputError thrown from a callback is turned into a one-line message and exit 2 by main.
#include <CLI/CLI.hpp>
#include <span>

namespace uavplan::cli {

struct CommandContext {
  int exit_code = 0;
  /// The program's own argv (a command that hands itself to another program passes it on).
  std::span<char* const> arguments;
};

void add_validate_command(CLI::App& app, CommandContext& context);
void add_check_command(CLI::App& app, CommandContext& context);
void add_export_command(CLI::App& app, CommandContext& context);
void add_map_command(CLI::App& app, CommandContext& context);
void add_run_command(CLI::App& app, CommandContext& context);
void add_compare_command(CLI::App& app, CommandContext& context);
void add_plot_command(CLI::App& app, CommandContext& context);
void add_bench_voxel_command(CLI::App& app, CommandContext& context);
void add_plan_command(CLI::App& app, CommandContext& context);
void add_campaign_command(CLI::App& app, CommandContext& context);
/// `bench peers`: peers_command.cpp with UAVPLAN_WITH_PEERS, bench_peers_unavailable.cpp without.
void add_bench_command(CLI::App& app, CommandContext& context);

}  // namespace uavplan::cli
