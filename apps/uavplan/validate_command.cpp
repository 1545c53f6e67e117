#include "command.hpp"

namespace uavplan::cli {

// Placeholder registration until the validate command is implemented (issue 2).
void add_validate_command(CLI::App& app, CommandContext& context) {
  auto* cmd = app.add_subcommand("validate", "validate (not implemented yet)");
  cmd->callback([&context] { context.exit_code = 4; });
}

}  // namespace uavplan::cli
