// A map fused where it is read (LazyFusedLayer, taken with FloorBuild::on_demand here on a
// small scene, as a large map takes it) holds at every node of its fused grid and threat
// field the value a map fused whole holds, bit for bit, with threats known when it is built
// and pop-ups recorded after (an n = 1 radar among them, which reaches every node), and its
// queries answer the same; what is read stays a part of the map; the flight's copy and the
// judge's that record the same pop-up share one layer; and threads reading the shared layer
// at once (tests/tsan/run.sh builds this under ThreadSanitizer) see the same values.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <thread>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"

#include "../support/same_bits.hpp"

namespace uavplan {
namespace {

using test_support::same_bits;

// Coarse hills under three threats: a steep one, an n = 3 one half off the map (its window
// clamped to the edge) and a weak one under the ground (written, never raising it).
MapSpec hills(FloorBuild how) {
  MapSpec spec;
  spec.bounds = {0.0, 20000.0, 0.0, 15000.0};
  spec.resolution_m = 50.0;  // 401 x 301 nodes, 13 x 10 tiles
  spec.base_terrain = BaseTerrain{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  spec.peaks = {{"a", 6000, 5000, 900, 1500, 1200}, {"b", 14000, 9000, 700, 900, 2000}};
  spec.threats = {{"steep", 10000, 7000, 400.0, 1.0, 4.0, 4.0, 1.0},
                  {"edge", 19500, 1000, 900.0, 1.0, 0.5, 0.8, 3.0},
                  {"under", 4000, 12000, 20.0, 1.0, 1.0, 1.0, 2.0}};
  spec.buildings = {{"tower", {{3000, 3000}, {3300, 3000}, {3300, 3400}, {3000, 3400}}, 900.0}};
  spec.floor_build = how;
  return spec;
}

// A pop-up radar with n = 1 (its 1/r^2 tail reaches the whole map) and a small pop-up.
const Threat radar{"radar", 12000, 4000, 1500.0, 1.0, 0.6, 0.6, 1.0};
const Threat small{"small", 5000, 9000, 600.0, 1.0, 8.0, 8.0, 1.0};

/// Each node of the fused grid and the threat field, read on the lazy map through a query
/// of that node alone, against the eager map's.
void expect_same_nodes(const EquivalentDigitalMap& lazy, const EquivalentDigitalMap& eager) {
  const HeightGrid& fused = eager.fused_grid_everywhere();
  const HeightGrid& field = eager.threat_grid_everywhere();
  for (std::size_t j = 0; j < fused.rows(); ++j) {
    for (std::size_t i = 0; i < fused.columns(); ++i) {
      const double x = fused.node_x_m(i), y = fused.node_y_m(j);
      ASSERT_TRUE(same_bits(lazy.fused_grid_over(MapBounds{x, x, y, y}).at(i, j), fused.at(i, j))) << i << ", " << j;
      ASSERT_TRUE(same_bits(lazy.threat_height_m(x, y), eager.threat_height_m(x, y))) << i << ", " << j;
    }
  }
  // And the summaries and the grids filled whole.
  const HeightGrid& lazy_fused = lazy.fused_grid_everywhere();
  const HeightGrid& lazy_field = lazy.threat_grid_everywhere();
  for (std::size_t j = 0; j < fused.rows(); ++j) {
    for (std::size_t i = 0; i < fused.columns(); ++i) {
      ASSERT_TRUE(same_bits(lazy_fused.at(i, j), fused.at(i, j))) << i << ", " << j;
      ASSERT_TRUE(same_bits(lazy_field.at(i, j), field.at(i, j))) << i << ", " << j;
    }
  }
  std::mt19937_64 rng(341);
  std::uniform_real_distribution<double> x(0.0, 19000.0), y(0.0, 14000.0), side(0.0, 1500.0);
  for (int k = 0; k < 300; ++k) {
    const double x0 = x(rng), y0 = y(rng);
    const MapBounds box{x0, x0 + side(rng), y0, y0 + side(rng)};
    ASSERT_TRUE(same_bits(lazy_fused.summary_max_in(box), fused.summary_max_in(box))) << k;
  }
}

/// Random queries of every kind that reads the fused grid or the floor over it.
void expect_same_answers(const EquivalentDigitalMap& lazy, const EquivalentDigitalMap& eager, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-500.0, 20500.0), y(-500.0, 15500.0), z(0.0, 2500.0), side(0.0, 3000.0);
  const PieceQuery precise{};
  for (int k = 0; k < 300; ++k) {
    const Vec3 a(x(rng), y(rng), z(rng));
    const Vec3 b = a + Vec3(side(rng) - 1500.0, side(rng) - 1500.0, z(rng) - 1250.0);
    ASSERT_TRUE(same_bits(lazy.obstacle_height_m(a.x(), a.y()), eager.obstacle_height_m(a.x(), a.y()))) << k;
    ASSERT_TRUE(same_bits(lazy.threat_height_m(a.x(), a.y()), eager.threat_height_m(a.x(), a.y()))) << k;
    ASSERT_TRUE(same_bits(lazy.clearance_floor_m(a.x(), a.y()), eager.clearance_floor_m(a.x(), a.y()))) << k;
    ASSERT_EQ(lazy.floor_clears(a.x(), a.y(), a.z(), 40.0), eager.floor_clears(a.x(), a.y(), a.z(), 40.0)) << k;
    const PathPiece piece = PathPiece::line(a, b, 0);
    for (const auto& [l, e] :
         {std::pair{lazy.max_floor_excess(piece, precise), eager.max_floor_excess(piece, precise)},
          std::pair{lazy.max_obstacle_excess(piece, precise), eager.max_obstacle_excess(piece, precise)}}) {
      ASSERT_TRUE(same_bits(l.value, e.value)) << k;
      ASSERT_TRUE(same_bits(l.u, e.u)) << k;
    }
    const MapBounds box{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())};
    ASSERT_TRUE(same_bits(lazy.floor_upper_bound_m(box), eager.floor_upper_bound_m(box))) << k;
    ASSERT_TRUE(same_bits(lazy.floor_node_upper_bound_m(box), eager.floor_node_upper_bound_m(box))) << k;
    ASSERT_TRUE(same_bits(lazy.obstacle_distance_m(a, 300.0, 800.0), eager.obstacle_distance_m(a, 300.0, 800.0))) << k;
  }
}

TEST(LazyFusedLayer, ThreatsKnownAtBuildAndPopUpsRecordedAfterReadAsTheEagerFusionNodeForNode) {
  const EquivalentDigitalMap eager(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  ASSERT_FALSE(eager.fused_tiles().has_value()) << "fused whole";
  ASSERT_TRUE(lazy.fused_tiles().has_value()) << "fused where read";
  // The threats raise the fused grid over the ground somewhere: there is something to fuse.
  std::size_t raised = 0;
  const HeightGrid& ground = eager.ground_grid();
  for (std::size_t j = 0; j < ground.rows(); ++j)
    for (std::size_t i = 0; i < ground.columns(); ++i)
      raised += eager.fused_grid_everywhere().at(i, j) > ground.at(i, j);
  ASSERT_GT(raised, 100u);

  // A flight's copy records the pop-ups after the build; a judge's map takes them while it
  // is inflated by another margin.
  EquivalentDigitalMap eager_flight = eager, lazy_flight = lazy;
  eager_flight.add_threat(radar);
  lazy_flight.add_threat(radar);
  eager_flight.add_threat(small);
  lazy_flight.add_threat(small);
  const std::vector<Threat> pop_ups{radar, small};
  const EquivalentDigitalMap eager_judge = eager.with_lateral_margin(60.0, pop_ups);
  const EquivalentDigitalMap lazy_judge = lazy.with_lateral_margin(60.0, pop_ups);
  using Pair = std::pair<const EquivalentDigitalMap*, const EquivalentDigitalMap*>;
  ASSERT_EQ(lazy_flight.revision(), eager_flight.revision());
  ASSERT_TRUE(lazy_flight.changed_region().has_value());

  // Queries round the radar read a part of the map, not all of it.
  for (double px = 10000; px <= 14000; px += 97) {
    for (const auto& [l, e] : {Pair{&lazy_flight, &eager_flight}, Pair{&lazy_judge, &eager_judge}}) {
      ASSERT_TRUE(same_bits(l->clearance_floor_m(px, 5000.0), e->clearance_floor_m(px, 5000.0))) << px;
      ASSERT_TRUE(same_bits(l->obstacle_height_m(px, 3000.0), e->obstacle_height_m(px, 3000.0))) << px;
    }
  }
  for (const EquivalentDigitalMap* m : std::initializer_list<const EquivalentDigitalMap*>{&lazy_flight, &lazy_judge}) {
    ASSERT_TRUE(m->fused_tiles().has_value());
    EXPECT_GT(m->fused_tiles()->filled, 0u);
    EXPECT_LT(m->fused_tiles()->filled, m->fused_tiles()->total / 4);
    EXPECT_FALSE(m->floor_dilated_everywhere());
  }

  expect_same_answers(lazy, eager, 1);
  expect_same_answers(lazy_flight, eager_flight, 2);
  expect_same_answers(lazy_judge, eager_judge, 3);

  expect_same_nodes(lazy, eager);
  expect_same_nodes(lazy_flight, eager_flight);
  expect_same_nodes(lazy_judge, eager_judge);
  EXPECT_EQ(lazy_flight.fused_tiles()->filled, lazy_flight.fused_tiles()->total);
  // The floors over the layers filled whole are the eager floors.
  for (const auto& [l, e] : {Pair{&lazy_flight, &eager_flight}, Pair{&lazy_judge, &eager_judge}}) {
    const HeightGrid& lf = l->floor_grid();
    const HeightGrid& ef = e->floor_grid();
    for (std::size_t j = 0; j < ef.rows(); ++j)
      for (std::size_t i = 0; i < ef.columns(); ++i) ASSERT_TRUE(same_bits(lf.at(i, j), ef.at(i, j))) << i << ", " << j;
  }
}

// The case the other tests leave out: a pop-up with a small window recorded after the
// tiles round it were filled (the floor keeps the tiles out of the new window's reach and
// forgets the rest). Read before and after, the lazy map must answer as the eager one, and
// the pop-up must raise the fused grid somewhere there (else nothing is tested).
TEST(LazyFusedLayer, APopUpRecordedAfterItsTilesWereReadReadsAsTheEagerFusion) {
  const EquivalentDigitalMap eager(hills(FloorBuild::whole), 150.0);
  EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  EquivalentDigitalMap eager_flight = eager;
  std::vector<std::pair<double, double>> points;
  for (double px = 2000; px <= 8000; px += 131)
    for (double py = 6000; py <= 12000; py += 137) points.emplace_back(px, py);
  for (const auto& [px, py] : points) {
    ASSERT_TRUE(same_bits(lazy.clearance_floor_m(px, py), eager.clearance_floor_m(px, py))) << px << ", " << py;
    ASSERT_TRUE(same_bits(lazy.obstacle_height_m(px, py), eager.obstacle_height_m(px, py))) << px << ", " << py;
  }
  ASSERT_GT(lazy.fused_tiles()->filled, 0u);
  ASSERT_FALSE(lazy.floor_dilated_everywhere());

  const Threat late{"late", 5200, 8800, 700.0, 1.0, 6.0, 6.0, 3.0};
  lazy.add_threat(late);
  eager_flight.add_threat(late);
  std::size_t raised = 0;
  for (const auto& [px, py] : points)
    raised += eager_flight.obstacle_height_m(px, py) > eager.obstacle_height_m(px, py);
  ASSERT_GT(raised, 10u) << "the pop-up raises the fused grid where the tiles were read";
  for (const auto& [px, py] : points) {
    ASSERT_TRUE(same_bits(lazy.clearance_floor_m(px, py), eager_flight.clearance_floor_m(px, py))) << px << ", " << py;
    ASSERT_TRUE(same_bits(lazy.obstacle_height_m(px, py), eager_flight.obstacle_height_m(px, py))) << px << ", " << py;
    ASSERT_TRUE(same_bits(lazy.threat_height_m(px, py), eager_flight.threat_height_m(px, py))) << px << ", " << py;
  }
  EXPECT_LT(lazy.fused_tiles()->filled, lazy.fused_tiles()->total);
  expect_same_answers(lazy, eager_flight, 5);
  expect_same_nodes(lazy, eager_flight);
  const HeightGrid& lf = lazy.floor_grid();
  const HeightGrid& ef = eager_flight.floor_grid();
  for (std::size_t j = 0; j < ef.rows(); ++j)
    for (std::size_t i = 0; i < ef.columns(); ++i) ASSERT_TRUE(same_bits(lf.at(i, j), ef.at(i, j))) << i << ", " << j;
}

TEST(LazyFusedLayer, TheFlightAndItsJudgeRecordingOnePopUpShareOneLayer) {
  const EquivalentDigitalMap planning(hills(FloorBuild::on_demand), 150.0);
  EquivalentDigitalMap flight = planning;
  flight.add_threat(radar);
  const std::vector<Threat> early{radar};
  const EquivalentDigitalMap judge = planning.with_lateral_margin(60.0, early);
  const EquivalentDigitalMap contingency = flight.with_lateral_margin(100.0);
  const MapBounds box{9000.0, 9500.0, 6000.0, 6400.0};
  // One grid object: what one fills, the others read.
  EXPECT_EQ(&flight.fused_grid_over(box), &judge.fused_grid_over(box));
  EXPECT_EQ(&flight.fused_grid_over(box), &contingency.fused_grid_over(box));
  EXPECT_NE(&flight.fused_grid_over(box), &planning.fused_grid_over(box));
  const std::size_t filled = judge.fused_tiles()->filled;
  EXPECT_GT(filled, 0u);
  EXPECT_EQ(flight.fused_tiles()->filled, filled);
  // A different pop-up is another layer, which starts with nothing filled.
  EquivalentDigitalMap other = planning;
  other.add_threat(small);
  EXPECT_NE(&other.fused_grid_over(box), &flight.fused_grid_over(box));
  // Recorded eagerly, the same values.
  MapSpec known = hills(FloorBuild::whole);
  known.threats.push_back(radar);
  const EquivalentDigitalMap built(known, 60.0);
  for (double px = 8000; px <= 12000; px += 173) {
    for (double py = 5000; py <= 9000; py += 191) {
      ASSERT_TRUE(same_bits(judge.clearance_floor_m(px, py), built.clearance_floor_m(px, py)));
      ASSERT_TRUE(same_bits(judge.obstacle_height_m(px, py), built.obstacle_height_m(px, py)));
    }
  }
}

TEST(LazyFusedLayer, ThreadsReadingOneSharedLayerAtOnceReadTheEagerValues) {
  const EquivalentDigitalMap planning(hills(FloorBuild::on_demand), 150.0);
  MapSpec known = hills(FloorBuild::whole);
  known.threats.push_back(radar);
  const EquivalentDigitalMap built(known, 150.0);
  const EquivalentDigitalMap built_judged(known, 60.0);
  constexpr int threads = 4;
  std::vector<int> mismatches(threads, 0), reads(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      // Each thread's own flight and judge, all four pairs on the one layer of the radar.
      EquivalentDigitalMap flight = planning;
      flight.add_threat(radar);
      const std::vector<Threat> early{radar};
      const EquivalentDigitalMap judged = planning.with_lateral_margin(60.0, early);
      std::mt19937_64 rng(500 + t);
      std::uniform_real_distribution<double> x(0.0, 20000.0), y(0.0, 15000.0), side(0.0, 900.0);
      for (int q = 0; q < 300; ++q) {
        const double px = x(rng), py = y(rng);
        const MapBounds box{px, px + side(rng), py, py + side(rng)};
        mismatches[t] += !same_bits(flight.clearance_floor_m(px, py), built.clearance_floor_m(px, py));
        mismatches[t] += !same_bits(judged.clearance_floor_m(px, py), built_judged.clearance_floor_m(px, py));
        mismatches[t] += !same_bits(flight.obstacle_height_m(px, py), built.obstacle_height_m(px, py));
        mismatches[t] += !same_bits(judged.threat_height_m(px, py), built.threat_height_m(px, py));
        mismatches[t] += !same_bits(flight.floor_upper_bound_m(box), built.floor_upper_bound_m(box));
        reads[t] += 5;
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) {
    EXPECT_EQ(mismatches[t], 0) << "thread " << t;
    EXPECT_EQ(reads[t], 1500) << "thread " << t;
  }
}

}  // namespace
}  // namespace uavplan
