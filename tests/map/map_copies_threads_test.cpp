// A campaign's flights copy one planning map from several threads and fuse their own
// pop-ups into their copies (and into their judges' maps) at once: the copies share the
// planning map's grids until they write them (docs/performance.md, "Maps that share their
// grids"). Also built under ThreadSanitizer (tests/tsan/run.sh).
#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

TEST(MapCopies, ThreadsChangingTheirCopiesAtOnceLeaveThePlanningMapAsItWas) {
  MapSpec spec;
  spec.bounds = {0.0, 10000.0, 0.0, 6000.0};
  spec.resolution_m = 100.0;
  spec.peaks = {{"ridge", 5000, 3000, 900, 1500, 1200}};
  spec.threats = {{"static", 2000, 1000, 300.0, 1.0, 1.0, 1.0, 1.0}};
  const EquivalentDigitalMap planning(spec, 130.0);
  const EquivalentDigitalMap twin(spec, 130.0);
  constexpr int threads = 4;
  std::vector<Threat> pop_ups;
  std::vector<EquivalentDigitalMap> built, built_judged;
  for (int t = 0; t < threads; ++t) {
    pop_ups.push_back(Threat{"pop-up", 1200.0 + 2500.0 * t, 800.0 + 1200.0 * t, 700.0, 1.0, 8.0, 8.0, 1.0});
    MapSpec known = spec;
    known.threats.push_back(pop_ups.back());
    built.emplace_back(known, 130.0);
    built_judged.emplace_back(known, 60.0);
  }
  std::vector<int> mismatches(threads, 0), reads(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      EquivalentDigitalMap flight = planning;
      EquivalentDigitalMap judged = planning.with_lateral_margin(60.0);
      flight.add_threat(pop_ups[t]);
      judged.add_threat(pop_ups[t]);
      std::mt19937_64 rng(300 + t);
      std::uniform_real_distribution<double> x(0.0, 10000.0), y(0.0, 6000.0), side(0.0, 900.0);
      for (int q = 0; q < 400; ++q) {
        const double px = x(rng), py = y(rng);
        const MapBounds box{px, px + side(rng), py, py + side(rng)};
        mismatches[t] += flight.clearance_floor_m(px, py) != built[t].clearance_floor_m(px, py);
        mismatches[t] += judged.clearance_floor_m(px, py) != built_judged[t].clearance_floor_m(px, py);
        mismatches[t] += flight.floor_upper_bound_m(box) != built[t].floor_upper_bound_m(box);
        mismatches[t] += planning.clearance_floor_m(px, py) != twin.clearance_floor_m(px, py);
        mismatches[t] += planning.floor_upper_bound_m(box) != twin.floor_upper_bound_m(box);
        reads[t] += 5;
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) {
    EXPECT_EQ(mismatches[t], 0) << "thread " << t;
    EXPECT_EQ(reads[t], 2000) << "thread " << t;
  }
  // The pop-ups do change the floor where they stand, so the comparisons could fail.
  for (int t = 0; t < threads; ++t) {
    EXPECT_GT(built[t].clearance_floor_m(pop_ups[t].x_m, pop_ups[t].y_m),
              planning.clearance_floor_m(pop_ups[t].x_m, pop_ups[t].y_m) + 100.0);
  }
}

}  // namespace
}  // namespace uavplan
