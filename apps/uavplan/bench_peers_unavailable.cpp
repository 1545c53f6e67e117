// `uavplan bench peers` in a build without the peers: says how to get them and exits 2.
#include <iostream>

#include "bench_peers.hpp"

namespace uavplan::cli {

int run_bench_peers(PeersArgs, std::span<char* const>) {
  std::cerr << "uavplan: error: `bench peers` needs a build with -DUAVPLAN_WITH_PEERS=ON "
               "(OMPL and pagmo2: UAVPLAN_WITH_PEERS=1 ./scripts/setup.sh)\n";
  return 2;
}

}  // namespace uavplan::cli
