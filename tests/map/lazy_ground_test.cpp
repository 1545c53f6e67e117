// The ground of a large map sampled a tile at a time where it is read (AnalyticGroundFiller)
// holds the very doubles of the ground sampled whole, whatever the order of the tiles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/height_grid.hpp"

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
    for (const std::size_t tile : {std::size_t{32}, std::size_t{7}, std::size_t{1}}) {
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

}  // namespace
}  // namespace uavplan
