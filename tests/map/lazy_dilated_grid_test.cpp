#include "uavplan/map/lazy_dilated_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "uavplan/map/grid_dilation.hpp"

namespace uavplan {
namespace {

/// Rough random ground: the dilation differs from the field at nearly every node, so a
/// node read before it was dilated shows.
HeightGrid rough_field(std::size_t columns, std::size_t rows, double spacing, std::uint64_t seed) {
  HeightGrid g(MapBounds{0.0, double(columns - 1) * spacing, 0.0, double(rows - 1) * spacing}, spacing);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> h(0.0, 300.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = h(rng);
  g.rebuild_summary();
  return g;
}

/// The eager reference: the whole dilation and its summary.
HeightGrid eager(const HeightGrid& field, double r) {
  HeightGrid d = dilate_height_grid(field, r);
  d.rebuild_summary();
  return d;
}

MapBounds random_box(std::mt19937_64& rng, const MapBounds& b, double largest_m) {
  std::uniform_real_distribution<double> x(b.x_min_m - 30.0, b.x_max_m + 30.0), y(b.y_min_m - 30.0, b.y_max_m + 30.0);
  std::uniform_real_distribution<double> size(0.0, largest_m);
  const double x0 = x(rng), y0 = y(rng);
  return MapBounds{x0, x0 + size(rng), y0, y0 + size(rng)};
}

/// What a query over the box reads, checked against the eager grid: bilinear heights
/// across the box and the summary bound over it.
void expect_box_reads_match(const HeightGrid& lazy, const HeightGrid& ref, const MapBounds& box) {
  for (int k = 0; k <= 4; ++k) {
    for (int l = 0; l <= 4; ++l) {
      const double x = box.x_min_m + (box.x_max_m - box.x_min_m) * k / 4.0;
      const double y = box.y_min_m + (box.y_max_m - box.y_min_m) * l / 4.0;
      ASSERT_EQ(lazy.bilinear(x, y), ref.bilinear(x, y)) << "at " << x << ", " << y;
    }
  }
  ASSERT_EQ(lazy.summary_max_in(box), ref.summary_max_in(box))
      << "box " << box.x_min_m << ".." << box.x_max_m << " x " << box.y_min_m << ".." << box.y_max_m;
}

/// Every node of the lazily dilated grid, once dilated everywhere, equals the eager one.
void expect_whole_grid_matches(const LazyDilatedGrid& lazy, const HeightGrid& field, const HeightGrid& ref) {
  const HeightGrid& all = lazy.everywhere(field);
  for (std::size_t j = 0; j < field.rows(); ++j)
    for (std::size_t i = 0; i < field.columns(); ++i) ASSERT_EQ(all.at(i, j), ref.at(i, j)) << i << ", " << j;
}

/// A rough field, its eager dilation and a lazy one not yet read.
struct Case {
  HeightGrid field;
  HeightGrid ref;
  LazyDilatedGrid lazy;
  Case(std::size_t columns, std::size_t rows, std::uint64_t seed, double r)
      : field(rough_field(columns, rows, 10.0, seed)), ref(eager(field, r)) {
    lazy.reset(field, r);
  }
};

TEST(LazyDilatedGrid, WhatAQueryReadsIsTheWholeDilationsValueAndSummary) {
  // 150 x 110 nodes: 5 x 4 tiles, the last ones partial, so tile and block edges fall
  // apart from the grid's edge.
  const HeightGrid field = rough_field(150, 110, 10.0, 7);
  for (const double r : {6.0, 27.0}) {  // under a cell (no window), several cells (window)
    const HeightGrid ref = eager(field, r);
    LazyDilatedGrid lazy;
    lazy.reset(field, r);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> px(-40.0, 1530.0), py(-40.0, 1130.0);
    for (int q = 0; q < 400; ++q) {
      // Points first (the hot path's single flag), then boxes of a piece's size.
      const double x = px(rng), y = py(rng);
      ASSERT_EQ(lazy.at_point(field, x, y).bilinear(x, y), ref.bilinear(x, y)) << "r " << r << " at " << x << ", " << y;
      const MapBounds box = random_box(rng, field.bounds(), 250.0);
      expect_box_reads_match(lazy.over(field, box), ref, box);
    }
    // Then every node and block.
    expect_whole_grid_matches(lazy, field, ref);
    const HeightGrid& all = lazy.everywhere(field);
    for (int q = 0; q < 200; ++q) {
      const MapBounds box = random_box(rng, field.bounds(), 150.0);
      ASSERT_EQ(all.summary_max_in(box), ref.summary_max_in(box));
    }
  }
}

TEST(LazyDilatedGrid, AQueryDilatesOnlyTheTilesNearIt) {
  // Not a speed claim: that a first query leaves the far tiles alone is what the lazy
  // map is for, and that the first read of a tile is exact is checked above.
  const HeightGrid field = rough_field(200, 200, 10.0, 3);
  LazyDilatedGrid lazy;
  lazy.reset(field, 6.0);
  const HeightGrid ref = eager(field, 6.0);
  const HeightGrid& g = lazy.at_point(field, 5.0, 5.0);
  EXPECT_EQ(g.at(0, 0), ref.at(0, 0));
  // The far tiles still hold the fresh grid's zeros, not the dilation.
  int dilated_elsewhere = 0;
  for (std::size_t j = 170; j < 200; ++j) {
    for (std::size_t i = 170; i < 200; ++i) {
      EXPECT_EQ(g.at(i, j), 0.0) << i << ", " << j;
      dilated_elsewhere += ref.at(i, j) != 0.0;
    }
  }
  EXPECT_GT(dilated_elsewhere, 100);  // so the check above could fail
}

TEST(LazyDilatedGrid, APointByATilesEdgeReadsItsNeighboursNodesDilated) {
  // A box in the middle of a tile dilates that tile alone; a point in its last cell reads
  // the next tile's first nodes, which must then be dilated too.
  const HeightGrid field = rough_field(160, 160, 10.0, 17);
  const double r = 6.0;
  const HeightGrid ref = eager(field, r);
  const double tile_m = double(LazyDilatedGrid::tile_nodes) * 10.0;
  for (const double edge : {0.02, 0.98}) {  // by the tile's first and its last node
    LazyDilatedGrid lazy;
    lazy.reset(field, r);
    const double mid = 1.5 * tile_m;  // the middle of tile (1, 1)
    (void)lazy.over(field, MapBounds{mid, mid, mid, mid});
    for (double t = tile_m; t <= 2.0 * tile_m; t += 7.3) {
      const double x = tile_m * (1.0 + edge), y = t;
      ASSERT_EQ(lazy.at_point(field, x, y).bilinear(x, y), ref.bilinear(x, y)) << x << ", " << y;
      ASSERT_EQ(lazy.at_point(field, y, x).bilinear(y, x), ref.bilinear(y, x)) << y << ", " << x;
    }
  }
}

TEST(LazyDilatedGrid, AChangedFieldIsDilatedAgainWhereItsDilationCanChange) {
  HeightGrid field = rough_field(140, 120, 10.0, 5);
  const double r = 27.0;
  LazyDilatedGrid lazy;
  lazy.reset(field, r);
  (void)lazy.everywhere(field);
  // A tower in the middle of a tile: its dilation reaches the tile's neighbours' nodes
  // only within r; and one by a tile corner.
  const MapBounds changed{600.0, 640.0, 300.0, 330.0};
  for (std::size_t j = 0; j < field.rows(); ++j) {
    for (std::size_t i = 0; i < field.columns(); ++i) {
      const double x = field.node_x_m(i), y = field.node_y_m(j);
      if (x >= changed.x_min_m && x <= changed.x_max_m && y >= changed.y_min_m && y <= changed.y_max_m) {
        field.at(i, j) += 900.0;
      }
      if (i == 64 && j == 64) field.at(i, j) += 900.0;  // 64 = two tiles: a tile corner
    }
  }
  field.rebuild_summary();
  lazy.forget(field, changed);
  lazy.forget(field, MapBounds{640.0, 640.0, 640.0, 640.0});
  const HeightGrid ref = eager(field, r);
  // Points first: the single flag of a point's tile must have been cleared with it.
  for (double x = 560.0; x <= 700.0; x += 3.7) {
    for (double y = 260.0; y <= 700.0; y += 3.7) {
      ASSERT_EQ(lazy.at_point(field, x, y).bilinear(x, y), ref.bilinear(x, y)) << x << ", " << y;
    }
  }
  std::mt19937_64 rng(2);
  for (int q = 0; q < 300; ++q) {
    const MapBounds box = random_box(rng, field.bounds(), 200.0);
    expect_box_reads_match(lazy.over(field, box), ref, box);
  }
  expect_whole_grid_matches(lazy, field, ref);
}

TEST(LazyDilatedGrid, ACopyOfAPartlyDilatedGridGoesOnExactly) {
  const Case c(120, 100, 9, 14.0);
  const HeightGrid& field = c.field;
  const HeightGrid& ref = c.ref;
  (void)c.lazy.over(field, MapBounds{0.0, 300.0, 0.0, 300.0});
  const LazyDilatedGrid copy = c.lazy;
  LazyDilatedGrid source = c.lazy;
  LazyDilatedGrid moved(std::move(source));
  LazyDilatedGrid assigned;
  LazyDilatedGrid other = c.lazy;
  assigned = std::move(other);
  std::mt19937_64 rng(4);
  for (int q = 0; q < 200; ++q) {
    const MapBounds box = random_box(rng, field.bounds(), 200.0);
    expect_box_reads_match(copy.over(field, box), ref, box);
    expect_box_reads_match(moved.over(field, box), ref, box);
    expect_box_reads_match(assigned.over(field, box), ref, box);
  }
}

// A copy of a grid dilated everywhere shares its nodes; changing the copy must give it
// nodes of its own and leave the source's as they were.
TEST(LazyDilatedGrid, ACopyDilatedEverywhereSharesItsNodesUntilItChanges) {
  const Case c(140, 120, 17, 27.0);
  const HeightGrid& ref = c.ref;
  (void)c.lazy.everywhere(c.field);
  LazyDilatedGrid copy = c.lazy;
  EXPECT_EQ(&copy.everywhere(c.field), &c.lazy.everywhere(c.field));
  // A copy of a grid not yet dilated everywhere has nodes of its own at once: reads fill
  // its tiles, so sharing them would let one copy's reads write the other's nodes.
  LazyDilatedGrid partial;
  partial.reset(c.field, 27.0);
  (void)partial.over(c.field, MapBounds{0.0, 200.0, 0.0, 200.0});
  const LazyDilatedGrid partial_copy = partial;
  EXPECT_NE(&partial_copy.over(c.field, MapBounds{0.0, 10.0, 0.0, 10.0}),
            &partial.over(c.field, MapBounds{0.0, 10.0, 0.0, 10.0}));

  HeightGrid raised = c.field;
  const MapBounds tower{600.0, 640.0, 300.0, 330.0};
  for (std::size_t j = 0; j < raised.rows(); ++j)
    for (std::size_t i = 0; i < raised.columns(); ++i)
      if (tower.contains(raised.node_x_m(i), raised.node_y_m(j))) raised.at(i, j) += 900.0;
  raised.rebuild_summary();
  copy.forget(raised, tower);
  const HeightGrid raised_ref = eager(raised, 27.0);
  expect_whole_grid_matches(copy, raised, raised_ref);
  expect_whole_grid_matches(c.lazy, c.field, ref);
  EXPECT_NE(&copy.everywhere(raised), &c.lazy.everywhere(c.field));
  // The tower is there in the copy and not in the source.
  EXPECT_GT(copy.everywhere(raised).bilinear(620.0, 315.0), ref.bilinear(620.0, 315.0) + 500.0);
}

// A campaign's flights each copy the planning map and change their copy at once.
TEST(LazyDilatedGrid, ThreadsChangingTheirCopiesAtOnceLeaveTheSharedNodesAlone) {
  const Case c(200, 180, 19, 27.0);
  (void)c.lazy.everywhere(c.field);
  constexpr int threads = 4;
  std::vector<int> mismatches(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      HeightGrid raised = c.field;
      const double x0 = 200.0 + 300.0 * t;
      const MapBounds tower{x0, x0 + 40.0, 500.0, 540.0};
      for (std::size_t j = 0; j < raised.rows(); ++j)
        for (std::size_t i = 0; i < raised.columns(); ++i)
          if (tower.contains(raised.node_x_m(i), raised.node_y_m(j))) raised.at(i, j) += 900.0;
      raised.rebuild_summary();
      LazyDilatedGrid copy = c.lazy;
      copy.forget(raised, tower);
      const HeightGrid ref = eager(raised, 27.0);
      std::mt19937_64 rng(200 + t);
      for (int q = 0; q < 300; ++q) {
        const MapBounds box = random_box(rng, raised.bounds(), 300.0);
        const double x = 0.5 * (box.x_min_m + box.x_max_m), y = 0.5 * (box.y_min_m + box.y_max_m);
        if (copy.over(raised, box).bilinear(x, y) != ref.bilinear(x, y)) ++mismatches[t];
        if (c.lazy.over(c.field, box).bilinear(x, y) != c.ref.bilinear(x, y)) ++mismatches[t];
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
  expect_whole_grid_matches(c.lazy, c.field, c.ref);
}

TEST(LazyDilatedGrid, AQueryBeyondTheFarEdgeReadsTheEdgeNodesDilated) {
  // 33 x 33 nodes: the last tile holds a single column and row of nodes, and a query far
  // beyond the far edge reads the last two (the bilinear clamps), one in the tile before.
  // A void beside them must come through: the whole dilation has NaN where its margin
  // reaches (nodes 31), though those nodes themselves are not void.
  HeightGrid field = rough_field(33, 33, 10.0, 23);
  field.at(30, 20) = std::numeric_limits<double>::quiet_NaN();
  field.at(20, 30) = std::numeric_limits<double>::quiet_NaN();
  const double r = 6.0;
  const HeightGrid ref = eager(field, r);
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (const double far : {1.0e3, 1.0e6}) {
    LazyDilatedGrid lazy;
    lazy.reset(field, r);
    const double x = 320.0 + far, y = 200.0;  // beyond x_max, at the void's row
    EXPECT_TRUE(same(lazy.at_point(field, x, y).bilinear(x, y), ref.bilinear(x, y))) << far;
    EXPECT_TRUE(std::isnan(ref.bilinear(x, y)));  // so the check above could fail:
    EXPECT_FALSE(std::isnan(field.at(31, 20)));   // what an undilated node would give
    LazyDilatedGrid boxed;
    boxed.reset(field, r);
    const MapBounds box{200.0, 200.0, 320.0 + far, 320.0 + far};  // beyond y_max
    EXPECT_TRUE(same(boxed.over(field, box).bilinear(200.0, 320.0 + far), ref.bilinear(200.0, 320.0 + far)));
    EXPECT_TRUE(std::isnan(ref.bilinear(200.0, 320.0 + far)));
  }
}

TEST(LazyDilatedGrid, ThreadsReadingAtOnceSeeTheWholeDilation) {
  // A campaign's flights read one planning map from several threads.
  const Case c(260, 220, 13, 27.0);
  const HeightGrid& field = c.field;
  const HeightGrid& ref = c.ref;
  const LazyDilatedGrid& lazy = c.lazy;
  constexpr int threads = 4;
  std::vector<int> mismatches(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      std::mt19937_64 rng(100 + t);
      for (int q = 0; q < 600; ++q) {
        const MapBounds box = random_box(rng, field.bounds(), 300.0);
        const HeightGrid& g = lazy.over(field, box);
        const double x = 0.5 * (box.x_min_m + box.x_max_m), y = 0.5 * (box.y_min_m + box.y_max_m);
        if (g.bilinear(x, y) != ref.bilinear(x, y) || g.summary_max_in(box) != ref.summary_max_in(box)) {
          ++mismatches[t];
        }
        const HeightGrid& p = lazy.at_point(field, y, x);
        if (p.bilinear(y, x) != ref.bilinear(y, x)) ++mismatches[t];
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
  expect_whole_grid_matches(lazy, field, ref);
}

}  // namespace
}  // namespace uavplan
