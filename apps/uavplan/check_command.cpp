#include "command.hpp"

namespace uavplan::cli {

// Placeholder registration until the check command is implemented (issue 2).
void add_check_command(CLI::App& app, CommandContext& context) {
  auto* cmd = app.add_subcommand("check", "check (not implemented yet)");
  cmd->callback([&context] { context.exit_code = 4; });
}

}  // namespace uavplan::cli
