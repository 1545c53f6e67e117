#include <gtest/gtest.h>
#include <iostream>
#include <cmath>
#include "uavplan/planners/improved_sparse_astar.hpp"
#include "test_worlds.hpp"
namespace uavplan {
TEST(Scratch, Zig) {
  test::World w(test::flat_spec(12'000, 6'000), VehicleLimits{});
  auto pb = w.problem({1000, 3000, 200}, {11000, 3000, 200}, 40'000.0);
  std::vector<Vec3> q{pb.start};
  for (int k = 0; k < 9; ++k) { double h = (k % 2 == 0 ? 20 : -20) * M_PI / 180; q.push_back(q.back() + 1064.2 * Vec3(std::cos(h), std::sin(h), 0)); }
  q.push_back(pb.goal);
  ImprovedSparseAStar::reject_redundant_points(pb, q);
  for (auto& p : q) std::cout << p.transpose() << "\n";
}
TEST(Scratch, Mountain) {
  test::World w(test::paper_mountain_spec(), test::paper_vehicle());
  const auto pb = w.problem(test::paper_mountain_start, test::paper_mountain_goal);
  struct V { double xy; double z; int climbs; int head; };
  for (V var : {V{500, 100, 5, 7}, V{1000, 100, 5, 7}, V{1000, 200, 5, 7}, V{1000, 200, 3, 7}, V{500, 200, 3, 7}, V{1000, 250, 5, 5}}) {
    SparseAStarOptions o; o.cell_xy_m = var.xy; o.cell_z_m = var.z; o.climb_branches = var.climbs; o.heading_branches = var.head;
    std::cout << var.xy << " " << var.z << " " << var.climbs << " " << var.head << ": ";
    const auto r = SparseAStar(o).plan(pb, {});
    std::cout << to_string(r.status) << " t=" << r.stats.wall_time_s << " exp=" << r.stats.nodes_expanded << " gen=" << r.stats.nodes_generated << " peak=" << r.stats.open_peak << " L=" << r.cost.length_m << " J=" << r.cost.total << " pts=" << r.trajectory.size() << "\n";
    ImprovedSparseAStarOptions io; io.search = o;
    const auto ri = ImprovedSparseAStar(io).plan(pb, {});
    std::cout << to_string(ri.status) << " t=" << ri.stats.wall_time_s << " L=" << ri.cost.length_m << " J=" << ri.cost.total << " pts=" << ri.trajectory.size() << " feas=" << ri.verdict.feasible() << "\n";
  }
}
}
