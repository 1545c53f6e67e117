#include <gtest/gtest.h>
#include <cstdio>
#include "local_test_worlds.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
namespace uavplan {
TEST(Scratch, Curve) {
  MapSpec exp_spec = test::tower_world();
  exp_spec.threats.push_back(Threat{"sam", 10000, 12500, 100.0, 1.0, 2.0, 2.0, 1.0});
  std::vector<std::pair<const char*, MapSpec>> worlds{{"flat", test::flat_20km()}, {"ridge", test::ridge_world()}, {"tower", test::tower_world()}, {"exposure", exp_spec}};
  for (auto& [name, spec] : worlds) {
    const test::LocalWorld w(spec, test::ceiling_1000(), CostWeights{1.0, std::string(name) == "exposure" ? 5.0 : 1.0});
    for (std::size_t gens : {10, 20, 40, 80, 150, 400, 20000}) {
      for (std::uint64_t seed : {1, 2, 3}) {
        DeLocalReplannerOptions o; o.de.max_generations = gens;
        DeLocalReplanner de(o);
        const auto r = de.replan(w.problem(gens > 1000 ? 0.05 : 30.0, seed));
        std::printf("%s gens=%zu seed=%lu status=%s stop=%s it=%zu ev=%zu cost=%.1f len=%.1f t=%.2fms\n", name, gens, seed, std::string(to_string(r.status)).c_str(), r.stop_reason.c_str(), r.iterations, r.evaluations, r.cost.total, r.cost.length_m, r.wall_time_s*1e3);
      }
    }
    SparseAStarLocalReplanner a;
    const auto r = a.replan(w.problem());
    std::printf("%s ASTAR status=%s cost=%.1f len=%.1f t=%.2fms %s\n", name, std::string(to_string(r.status)).c_str(), r.cost.total, r.cost.length_m, r.wall_time_s*1e3, r.reason.c_str());
  }
}
}
