// `uavplan bench peers` in a build without the peers: says how to get them and exits 2.
#include <iostream>
#include <memory>

#include "command.hpp"

namespace uavplan::cli {

void add_bench_command(CLI::App& app, CommandContext& context) {
  auto* bench = app.add_subcommand("bench", "benchmarks against peer libraries");
  bench->require_subcommand(1);
  auto* cmd = bench->add_subcommand(
      "peers", "OMPL and pagmo2 peers (needs a build with -DUAVPLAN_WITH_PEERS=ON)");
  cmd->allow_extras();
  cmd->callback([&context] {
    std::cerr << "uavplan: error: `bench peers` needs a build with -DUAVPLAN_WITH_PEERS=ON "
                 "(OMPL and pagmo2: UAVPLAN_WITH_PEERS=1 ./scripts/setup.sh)\n";
    context.exit_code = 2;
  });
}

}  // namespace uavplan::cli
