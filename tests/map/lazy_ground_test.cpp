// The ground of a large map sampled a tile at a time where it is read (AnalyticGroundFiller)
// holds the very doubles of the ground sampled whole, whatever the order of the tiles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/map_memory_budget.hpp"
#include "uavplan/map/piece_extremum.hpp"
#include "uavplan/map/threat.hpp"
#include "uavplan/path/path_piece.hpp"

#include "../support/same_bits.hpp"

namespace uavplan {
namespace {

using test_support::same_bits;

struct Case {
  const char* name;
  AnalyticTerrain terrain;
};

/// Terrains whose cell bounds take each branch: the paper mountain (eq. 8's cone a peak at
/// the origin, which the bounds round x = 0 hold), a pit and a peak narrower than a cell,
/// eq. 8 with its cone a pit, and flat ground.
std::vector<Case> terrains() {
  const BaseTerrain paper{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  BaseTerrain pit = paper;
  pit.g = -0.35;
  const std::vector<Peak> peaks{{"a", 6000, 5000, 900, 1500, 1200}, {"b", 14000, 9000, 700, 900, 2000}};
  return {{"paper", AnalyticTerrain(paper, peaks, 1000.0)},
          {"narrow", AnalyticTerrain(std::nullopt,
                                     {{"pit", 4010, 3020, -300, 40, 60}, {"spike", 9050, 7070, 800, 30, 30}}, 1000.0)},
          {"cone pit", AnalyticTerrain(pit, {}, 1000.0)},
          {"flat", AnalyticTerrain(std::nullopt, {}, 1000.0)}};
}

/// The grid `filler` fills in tiles of `tile` nodes each way, in a shuffled order.
HeightGrid filled_in_tiles(const AnalyticGroundFiller& filler, const HeightGrid& shape, std::size_t tile,
                           unsigned seed) {
  HeightGrid out = HeightGrid::zeros_shaped_like(shape);
  std::vector<std::pair<std::size_t, std::size_t>> tiles;
  for (std::size_t j = 0; j < shape.rows(); j += tile)
    for (std::size_t i = 0; i < shape.columns(); i += tile) tiles.emplace_back(i, j);
  std::mt19937 rng(seed);
  std::shuffle(tiles.begin(), tiles.end(), rng);
  for (const auto& [i, j] : tiles) {
    filler.fill(i, std::min(i + tile, shape.columns()) - 1, j, std::min(j + tile, shape.rows()) - 1, out);
  }
  return out;
}

std::size_t differing_nodes(const HeightGrid& a, const HeightGrid& b) {
  std::size_t n = 0;
  for (std::size_t j = 0; j < a.rows(); ++j)
    for (std::size_t i = 0; i < a.columns(); ++i) n += same_bits(a.at(i, j), b.at(i, j)) ? 0 : 1;
  return n;
}

TEST(LazyGround, EveryTileSampledAloneHoldsTheNodesOfTheWholeSampling) {
  // The origin inside the grid, a far edge between nodes: 231 x 171 nodes.
  const HeightGrid shape(MapBounds{-3000.0, 20050.0, -2000.0, 15030.0}, 100.0);
  for (const Case& c : terrains()) {
    HeightGrid ground = HeightGrid::zeros_shaped_like(shape), low = HeightGrid::zeros_shaped_like(shape);
    c.terrain.sample_nodes(ground);
    c.terrain.sample_low_nodes(low);
    const AnalyticGroundFiller high_filler(c.terrain, AnalyticGroundFiller::Envelope::ground);
    const AnalyticGroundFiller low_filler(c.terrain, AnalyticGroundFiller::Envelope::low);
    // 1000: one tile of the whole grid, sampled in place as sample_nodes does.
    for (const std::size_t tile : {std::size_t{1000}, std::size_t{32}, std::size_t{7}, std::size_t{1}}) {
      EXPECT_EQ(differing_nodes(ground, filled_in_tiles(high_filler, shape, tile, 34)), 0u) << c.name << " " << tile;
      EXPECT_EQ(differing_nodes(low, filled_in_tiles(low_filler, shape, tile, 35)), 0u) << c.name << " " << tile;
    }
  }
}

TEST(LazyGround, TheEnvelopesSampledInTilesDifferWhereTheTerrainBends) {
  // The comparison above would pass on a filler that wrote the formula itself into both; the
  // two envelopes bound the terrain from either side, so they part on rough ground.
  const HeightGrid shape(MapBounds{0.0, 5000.0, 0.0, 4000.0}, 100.0);
  const AnalyticTerrain paper = terrains()[0].terrain;
  const HeightGrid high =
      filled_in_tiles(AnalyticGroundFiller(paper, AnalyticGroundFiller::Envelope::ground), shape, 32, 1);
  const HeightGrid low =
      filled_in_tiles(AnalyticGroundFiller(paper, AnalyticGroundFiller::Envelope::low), shape, 32, 1);
  std::size_t below = 0;
  for (std::size_t j = 0; j < shape.rows(); ++j) {
    for (std::size_t i = 0; i < shape.columns(); ++i) {
      const double h = paper.height_m(shape.node_x_m(i), shape.node_y_m(j));
      ASSERT_LE(low.at(i, j), h);
      ASSERT_GE(high.at(i, j), h);
      below += low.at(i, j) < high.at(i, j) ? 1 : 0;
    }
  }
  EXPECT_GT(below, shape.columns() * shape.rows() / 2);
}

/// Rough hills with a threat on 231 x 171 nodes, the origin inside (eq. 8's cone there).
MapSpec hills(FloorBuild how) {
  MapSpec spec;
  spec.bounds = {-3000.0, 20050.0, -2000.0, 15030.0};
  spec.resolution_m = 100.0;
  spec.base_terrain = BaseTerrain{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  spec.peaks = {{"a", 6000, 5000, 900, 1500, 1200}, {"b", 14000, 9000, 700, 900, 2000}};
  spec.threats = {{"radar", 10000, 7000, 400.0, 1.0, 1.0, 1.0, 1.0}};
  spec.floor_build = how;
  return spec;
}

TEST(LazyGround, AMapBuiltWhereReadSamplesItsGroundThereWithTheWholeMapsValues) {
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  ASSERT_FALSE(whole.ground_tiles().has_value());
  ASSERT_TRUE(lazy.ground_tiles().has_value());
  EXPECT_EQ(lazy.ground_tiles()->filled, 0u);  // nothing read yet
  // Points in one corner of the map: the ground, its low envelope, the floor over them.
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> x(-3500.0, 4000.0), y(-2500.0, 3000.0);
  for (int k = 0; k < 500; ++k) {
    const double px = x(rng), py = y(rng);
    ASSERT_TRUE(same_bits(whole.ground_height_m(px, py), lazy.ground_height_m(px, py))) << px << " " << py;
    ASSERT_TRUE(same_bits(whole.low_ground_height_m(px, py), lazy.low_ground_height_m(px, py))) << px << " " << py;
    ASSERT_TRUE(same_bits(whole.clearance_floor_m(px, py), lazy.clearance_floor_m(px, py))) << px << " " << py;
  }
  const std::size_t read = lazy.ground_tiles()->filled, total = lazy.ground_tiles()->total;
  EXPECT_GT(read, 0u);
  EXPECT_LT(read, total / 2) << "the corner's tiles alone";
  // Every node, once sampled everywhere.
  EXPECT_EQ(differing_nodes(whole.ground_grid(), lazy.ground_grid()), 0u);
  EXPECT_EQ(differing_nodes(whole.low_ground_grid(), lazy.low_ground_grid()), 0u);
  EXPECT_EQ(lazy.ground_tiles()->filled, total);
}

/// The same box and piece queries, bit for bit, on both maps: boxes and pieces across tile
/// edges (32 nodes, 3200 m here) and points near the far edge, between its last nodes.
void expect_same_queries(const EquivalentDigitalMap& whole, const EquivalentDigitalMap& lazy, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-3000.0, 20050.0), y(-2000.0, 15030.0), z(0.0, 1500.0);
  std::uniform_real_distribution<double> reach(-4000.0, 4000.0), edge(-150.0, 0.0);
  const PieceQuery precise{};
  for (int k = 0; k < 200; ++k) {
    const Vec3 a(x(rng), y(rng), z(rng));
    const Vec3 b(std::clamp(a.x() + reach(rng), -3000.0, 20050.0), std::clamp(a.y() + reach(rng), -2000.0, 15030.0),
                 z(rng));
    const MapBounds box{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())};
    ASSERT_TRUE(same_bits(whole.floor_upper_bound_m(box), lazy.floor_upper_bound_m(box))) << k;
    const PathPiece piece = PathPiece::line(a, b, 0);
    const PieceExtremum hw = whole.max_height_above_ground(piece, precise);
    const PieceExtremum hl = lazy.max_height_above_ground(piece, precise);
    ASSERT_TRUE(same_bits(hw.value, hl.value)) << k;
    ASSERT_TRUE(same_bits(hw.u, hl.u)) << k;
    const PieceExtremum fw = whole.max_floor_excess(piece, precise), fl = lazy.max_floor_excess(piece, precise);
    ASSERT_TRUE(same_bits(fw.value, fl.value)) << k;
    const double ex = 20050.0 + edge(rng), ey = 15030.0 + edge(rng);
    ASSERT_TRUE(same_bits(whole.ground_height_m(ex, ey), lazy.ground_height_m(ex, ey))) << ex << " " << ey;
    ASSERT_TRUE(same_bits(whole.low_ground_height_m(ex, ey), lazy.low_ground_height_m(ex, ey))) << ex << " " << ey;
    ASSERT_TRUE(same_bits(whole.clearance_floor_m(ex, ey), lazy.clearance_floor_m(ex, ey))) << ex << " " << ey;
  }
}

TEST(LazyGround, AMapBuiltWhereReadAnswersBoxAndPieceQueriesAcrossTilesAsTheWholeMap) {
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  ASSERT_TRUE(lazy.ground_tiles().has_value());
  expect_same_queries(whole, lazy, 71);
  EXPECT_EQ(differing_nodes(whole.floor_grid(), lazy.floor_grid()), 0u);
  EXPECT_EQ(differing_nodes(whole.fused_grid_everywhere(), lazy.fused_grid_everywhere()), 0u);
}

TEST(LazyGround, AMapBuiltWhereReadTakesAPopUpThreatAsTheWholeMap) {
  EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  (void)lazy.clearance_floor_m(12000.0, 9000.0);  // tiles read before the threat appears
  const double before = lazy.clearance_floor_m(12000.0, 9000.0);
  // Centred between tiles, high enough to top the ground round it.
  const Threat pop_up{"pop-up", 12800.0, 9600.0, 1500.0, 1.0, 1.0, 1.0, 1.0};
  whole.add_threat(pop_up);
  lazy.add_threat(pop_up);
  ASSERT_TRUE(lazy.ground_tiles().has_value());
  EXPECT_GT(lazy.clearance_floor_m(12000.0, 9000.0), before) << "the floor takes the threat where it was read";
  expect_same_queries(whole, lazy, 72);
  EXPECT_EQ(differing_nodes(whole.floor_grid(), lazy.floor_grid()), 0u);
  EXPECT_EQ(differing_nodes(whole.fused_grid_everywhere(), lazy.fused_grid_everywhere()), 0u);
}

TEST(LazyGround, AMapOfAnalyticGroundIsChargedOnlyForWhatItBuildsWhole) {
  MapSpec spec;
  spec.bounds = {0.0, 500000.0, 0.0, 500000.0};
  spec.resolution_m = 16.0;  // 9.8 x 10^8 nodes: 23 GB whole, under 1 GB built where read
  const double nodes = HeightGrid::node_count(spec.bounds, spec.resolution_m);
  ASSERT_TRUE(ground_sampled_where_read(spec));
  const double lazy_bytes = map_grid_bytes(spec);
  EXPECT_LT(lazy_bytes, spec.memory_budget_bytes);
  EXPECT_GT(lazy_bytes, nodes * 3.0 * 0.25) << "three grids' block summaries at least";
  // A raster (or any ground given whole) is charged its 8 bytes a node.
  EXPECT_GT(map_grid_bytes(spec, true), nodes * 2.0 * 8.0);
  spec.floor_build = FloorBuild::whole;
  EXPECT_FALSE(ground_sampled_where_read(spec));
  EXPECT_GT(map_grid_bytes(spec), nodes * 3.0 * 8.0);
}

TEST(LazyGround, AWholeMapReaderIsRefusedAMapWhoseWholeBuildExceedsTheBudget) {
  MapSpec spec = hills(FloorBuild::on_demand);
  EXPECT_NO_THROW(require_whole_map_within_budget(spec, "uavplan validate"));
  // Built where read, the map fits a budget its whole build (five grids of 39,501 nodes,
  // about 1.6 MB) does not.
  spec.memory_budget_bytes = 0.5 * 1048576.0;
  ASSERT_LT(map_grid_bytes(spec), spec.memory_budget_bytes);
  ASSERT_GT(whole_map_grid_bytes(spec), spec.memory_budget_bytes);
  const EquivalentDigitalMap lazy(spec, 150.0);
  try {
    require_whole_map_within_budget(lazy.spec(), "uavplan validate");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "map.memory_budget_mb");
    EXPECT_NE(e.reason().find("uavplan validate"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lazy.ground_tiles()->filled, 0u) << "refused before anything is sampled";
}

TEST(LazyGround, ThreadsReadingTheGroundWhereItIsSampledReadTheWholeMapsValues) {
  // A campaign's flights share the planning map, whose ground reads fill (also under
  // ThreadSanitizer: tests/tsan/run.sh).
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  constexpr int threads = 4;
  std::vector<int> mismatches(threads, 0);
  std::vector<double> heights(threads, 0.0);  // the ground read, summed in order
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      const EquivalentDigitalMap flight = lazy;  // shares the ground sampled where read
      std::mt19937_64 rng(400 + t);
      std::uniform_real_distribution<double> x(-3000.0, 20050.0), y(-2000.0, 15030.0);
      for (int q = 0; q < 300; ++q) {
        const double px = x(rng), py = y(rng);
        const EquivalentDigitalMap& map = q % 2 ? flight : lazy;
        mismatches[t] += !same_bits(map.ground_height_m(px, py), whole.ground_height_m(px, py));
        mismatches[t] += !same_bits(map.low_ground_height_m(px, py), whole.low_ground_height_m(px, py));
        mismatches[t] += !same_bits(map.clearance_floor_m(px, py), whole.clearance_floor_m(px, py));
        heights[t] += map.ground_height_m(px, py);
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) {
    EXPECT_EQ(mismatches[t], 0) << "thread " << t;
    // The same reads on the whole map, in the same order: the sum of real ground (not the
    // shape's zeros) to the bit.
    std::mt19937_64 rng(400 + t);
    std::uniform_real_distribution<double> x(-3000.0, 20050.0), y(-2000.0, 15030.0);
    double expected = 0.0;
    for (int q = 0; q < 300; ++q) {
      const double px = x(rng), py = y(rng);
      expected += whole.ground_height_m(px, py);
    }
    EXPECT_NE(expected, 0.0);
    EXPECT_TRUE(same_bits(heights[t], expected)) << "thread " << t;
  }
}

}  // namespace
}  // namespace uavplan
