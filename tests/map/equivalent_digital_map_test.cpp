#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/shape_intervals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace uavplan {
namespace {

// Flat ground at the datum: no base terrain layer at all.
MapSpec flat_spec() {
  MapSpec spec;
  spec.bounds = {0.0, 10000.0, 0.0, 6000.0};
  spec.resolution_m = 100.0;
  return spec;
}

TEST(EquivalentDigitalMap, Eq12FusesMaxOfLayers) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"p", 5000, 3000, 800, 1000, 1000}};
  spec.threats = {{"t", 2000, 3000, 500.0, 1.0, 1.0, 1.0, 1.0}};
  const EquivalentDigitalMap map(spec);
  // At grid nodes the fused height is max(z1, z2, z3), each layer raised by the bound that
  // makes its bilinear surface hold the formula over the cells round the node.
  // Peak centre: the threat's tail (500 / (1 + 9) = 50 m) is below the peak. The peak is
  // raised by its curvature bound h^2/8 |h| (2/x_s^2 + 2/y_s^2) = 4 m (less than its fall
  // over a cell, 800 (1 - e^-0.02) = 15.8 m).
  EXPECT_NEAR(map.obstacle_height_m(5000, 3000), 804.0, 1e-9);
  // The threat's centre: h^2/8 alpha n (2c + 2d) / (b^(n+1) unit^2) = 2.5 m.
  EXPECT_NEAR(map.obstacle_height_m(2000, 3000), 502.5, 1e-9);
  // Elsewhere at or above the formula, by much less.
  const double tail = 800.0 * std::exp(-9.0);
  EXPECT_GE(map.ground_height_m(2000, 3000), tail);
  EXPECT_LT(map.ground_height_m(2000, 3000), tail + 0.01);
  EXPECT_GE(map.threat_height_m(3000, 3000), 250.0);
  EXPECT_LT(map.threat_height_m(3000, 3000), 251.0);
}

TEST(EquivalentDigitalMap, BilinearBetweenNodes) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"p", 5000, 3000, 800, 1000, 1000}};
  const EquivalentDigitalMap map(spec);
  const double h00 = map.ground_height_m(4900, 2900), h10 = map.ground_height_m(5000, 2900);
  const double h01 = map.ground_height_m(4900, 3000), h11 = map.ground_height_m(5000, 3000);
  const double expected = 0.25 * (h00 + h10 + h01 + h11);
  EXPECT_NEAR(map.ground_height_m(4950, 2950), expected, 1e-9);
}

TEST(EquivalentDigitalMap, BuildingsAreExactPrisms) {
  MapSpec spec = flat_spec();
  spec.buildings = {{"tower", {{1000, 1000}, {1200, 1000}, {1200, 1300}, {1000, 1300}}, 250.0}};
  const EquivalentDigitalMap map(spec);
  EXPECT_DOUBLE_EQ(map.obstacle_height_m(1100, 1150), 250.0);
  EXPECT_DOUBLE_EQ(map.obstacle_height_m(1201, 1150), 0.0);  // sharp wall, no smearing
  EXPECT_DOUBLE_EQ(map.obstacle_height_m(999, 1150), 0.0);
}

TEST(EquivalentDigitalMap, ThreatProbabilityCombines) {
  MapSpec spec = flat_spec();
  spec.threats = {{"a", 3000, 3000, 100, 1, 1, 1, 1}, {"b", 5000, 3000, 100, 1, 1, 1, 1}};
  const EquivalentDigitalMap map(spec);
  // Midway: each p = 1 / (1 + 1) = 0.5, combined 1 - 0.5 * 0.5.
  EXPECT_NEAR(map.threat_probability({4000, 3000, 500}), 0.75, 1e-12);
}

// The batch answers a quadrature's samples in one call; it must be the point query's
// arithmetic, bit for bit, whatever the threats' exponents (pow or not) and count.
TEST(EquivalentDigitalMap, ThreatProbabilitiesAreThePointQueriesBitForBit) {
  for (int threats = 0; threats <= 3; ++threats) {
    MapSpec spec = flat_spec();
    spec.horizontal_unit_m = 1000.0;
    const Threat all[3] = {{"a", 3000, 3000, 100, 1, 1, 1, 1},
                           {"b", 5200, 2500, 100, 1.5, 0.7, 1.3, 2.0},
                           {"c", 8000, 4000, 100, 2, 1, 1, 0.5}};
    spec.threats.assign(all, all + threats);
    const EquivalentDigitalMap map(spec);
    std::mt19937 rng(7u + unsigned(threats));
    std::uniform_real_distribution<double> x(-500, 10500), y(-500, 6500), z(0, 2000);
    std::vector<Vec3> points(37);
    for (Vec3& p : points) p = Vec3(x(rng), y(rng), z(rng));
    std::vector<double> batch(points.size(), -1.0);
    map.threat_probabilities(points, batch);
    for (std::size_t k = 0; k < points.size(); ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(batch[k]), std::bit_cast<std::uint64_t>(map.threat_probability(points[k])))
          << threats << " threats, point " << k;
    }
    if (threats > 0) { EXPECT_GT(*std::max_element(batch.begin(), batch.end()), 0.0); }
  }
}

TEST(EquivalentDigitalMap, RuntimeThreatTouchesOnlyItsRegion) {
  MapSpec spec = flat_spec();
  EquivalentDigitalMap map(spec);
  EXPECT_EQ(map.revision(), 0u);
  EXPECT_FALSE(map.changed_region().has_value());
  // Written where its field is at least the tail (2.5e-5 m): D <= 33, within 290 m (a
  // threat with n = 1 would reach the whole map).
  map.add_threat({"pop", 6000, 3000, 900, 1, 400, 400, 3});
  EXPECT_EQ(map.revision(), 1u);
  ASSERT_TRUE(map.changed_region().has_value());
  EXPECT_TRUE(map.changed_region()->contains(6000, 3000));
  EXPECT_FALSE(map.changed_region()->contains(100, 100));
  EXPECT_GE(map.obstacle_height_m(6000, 3000), 900.0);
  EXPECT_DOUBLE_EQ(map.obstacle_height_m(100, 100), 0.0);
  EXPECT_GT(map.threat_probability({6000, 3000, 10}), 0.99);

  NoFlyZone zone;
  zone.shape = NoFlyZone::Shape::Circle;
  zone.centre = {2000, 2000};
  zone.radius_m = 300;
  map.add_no_fly_zone(zone);
  EXPECT_EQ(map.revision(), 2u);
  EXPECT_NE(map.no_fly_zone_at({2100, 2000, 500}, 0.0), nullptr);
  EXPECT_EQ(map.no_fly_zone_at({2400, 2000, 500}, 0.0), nullptr);
}

// A threat added in flight must leave the map exactly as if it had been known from the
// start: the floor is dilated again only round the nodes the threat raised, so a threat
// whose long tail runs under a peak, and one that raises nothing, are the cases to check.
TEST(EquivalentDigitalMap, AThreatAddedInFlightGivesTheMapBuiltWithIt) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"ridge", 5000, 3000, 900, 1500, 1200}};
  spec.threats = {{"static", 2000, 1000, 300.0, 1.0, 1.0, 1.0, 1.0}};
  const Threat tail{"tail", 3500, 3000, 600.0, 1.0, 0.5, 0.5, 1.0};  // reaches the whole map
  // Under the ridge top, and written only within 370 m of it (a threat with n = 1 would
  // write its tail on the flat ground too).
  const Threat buried{"buried", 5000, 3000, 5.0, 1.0, 400.0, 400.0, 3.0};
  const Threat compact{"compact", 8200, 1500, 900.0, 1.0, 400.0, 400.0, 3.0};  // its box ends on the flat
  auto differing_nodes = [](const EquivalentDigitalMap& x, const EquivalentDigitalMap& y) {
    const HeightGrid& a = x.floor_grid();
    const HeightGrid& b = y.floor_grid();
    EXPECT_EQ(a.columns(), b.columns());
    EXPECT_EQ(a.rows(), b.rows());
    std::size_t differing = 0;
    for (std::size_t j = 0; j < std::min(a.rows(), b.rows()); ++j)
      for (std::size_t i = 0; i < std::min(a.columns(), b.columns()); ++i)
        differing +=
            a.at(i, j) != b.at(i, j) || x.fused_grid_everywhere().at(i, j) != y.fused_grid_everywhere().at(i, j);
    return differing;
  };
  // 130 m: more than a cell, the stencil reaches two nodes out; 350 m: a stencil wide
  // enough that the dilation skips it where a node tops its window.
  for (const double margin_m : {130.0, 350.0}) {
    for (const Threat& added : {tail, buried, compact}) {
      SCOPED_TRACE(added.name + " at " + std::to_string(margin_m) + " m");
      EquivalentDigitalMap in_flight(spec, margin_m);
      in_flight.add_threat(added);
      MapSpec known = spec;
      known.threats.push_back(added);
      const EquivalentDigitalMap from_start(known, margin_m);
      EXPECT_EQ(differing_nodes(in_flight, from_start), 0u);
      // The same threat fused while the map is inflated by another margin (the judge's).
      const EquivalentDigitalMap other(spec, 130.0);
      const std::vector<Threat> more{added};
      EXPECT_EQ(differing_nodes(other.with_lateral_margin(margin_m, more), from_start), 0u);
      EXPECT_EQ(other.with_lateral_margin(margin_m, more).spec().threats.size(), known.threats.size());
    }
  }
  // The cases are what they claim: the tail tops the flat ground far off but not the
  // ridge, and the buried threat tops nothing.
  const double ridge_top = 900.0;
  EXPECT_GT(tail.height_m(9000, 500, spec.horizontal_unit_m), 0.5);
  EXPECT_LT(tail.height_m(5000, 3000, spec.horizontal_unit_m), ridge_top - 300.0);
  EXPECT_LT(buried.height_m(5000, 3000, spec.horizontal_unit_m), 0.5 * ridge_top);
  const EquivalentDigitalMap bare(spec, 130.0);
  EquivalentDigitalMap with_buried(spec, 130.0);
  with_buried.add_threat(buried);
  std::size_t raised = 0;
  for (std::size_t j = 0; j < bare.fused_grid_everywhere().rows(); ++j)
    for (std::size_t i = 0; i < bare.fused_grid_everywhere().columns(); ++i)
      raised += with_buried.fused_grid_everywhere().at(i, j) != bare.fused_grid_everywhere().at(i, j);
  EXPECT_EQ(raised, 0u);
}

// The maps derived in flight (the judge's at another margin, the flight's after a pop-up)
// dilate their floor only where they are read (LazyDilatedGrid): read before anything
// dilates the rest, they must answer every query as the maps built with the change do.
TEST(EquivalentDigitalMap, AMapDerivedInFlightAnswersAsTheMapBuiltWithItBeforeItIsDilatedWhole) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"ridge", 5000, 3000, 900, 1500, 1200}};
  spec.threats = {{"static", 2000, 1000, 300.0, 1.0, 1.0, 1.0, 1.0}};
  const Threat added{"pop-up", 6500, 2000, 700.0, 1.0, 8.0, 8.0, 1.0};
  MapSpec known = spec;
  known.threats.push_back(added);
  const std::vector<Threat> more{added};
  const EquivalentDigitalMap planning(spec, 130.0);
  EquivalentDigitalMap in_flight = planning;
  in_flight.add_threat(added);
  const EquivalentDigitalMap judged = planning.with_lateral_margin(60.0, more);
  const EquivalentDigitalMap built_130(known, 130.0), built_60(known, 60.0);
  std::mt19937_64 rng(21);
  const MapBounds& b = spec.bounds;
  std::uniform_real_distribution<double> x(b.x_min_m - 200.0, b.x_max_m + 200.0),
      y(b.y_min_m - 200.0, b.y_max_m + 200.0);
  std::uniform_real_distribution<double> z(0.0, 1200.0), leg(-900.0, 900.0);
  PieceQuery precise;
  precise.precise = true;
  PieceQuery decision;
  decision.decide_at = -50.0;
  int floor_reads = 0;
  for (int q = 0; q < 600; ++q) {
    const double px = x(rng), py = y(rng);
    const Vec3 a(px, py, z(rng)), c(px + leg(rng), py + leg(rng), z(rng));
    const PathPiece piece = PathPiece::line(a, c, 0);
    const MapBounds box = piece.horizontal_bounds();
    using Pair = std::pair<const EquivalentDigitalMap*, const EquivalentDigitalMap*>;
    for (const auto& [lazy, built] : {Pair{&in_flight, &built_130}, Pair{&judged, &built_60}}) {
      ASSERT_EQ(lazy->clearance_floor_m(px, py), built->clearance_floor_m(px, py)) << "at " << px << ", " << py;
      const PieceExtremum e = lazy->max_floor_excess(piece, precise);
      const PieceExtremum f = built->max_floor_excess(piece, precise);
      ASSERT_EQ(e.value, f.value);
      ASSERT_EQ(e.u, f.u);
      ASSERT_EQ(lazy->max_floor_excess(piece, decision).value, built->max_floor_excess(piece, decision).value);
      ASSERT_EQ(lazy->floor_upper_bound_m(box), built->floor_upper_bound_m(box));
      floor_reads += 4;
    }
  }
  EXPECT_EQ(floor_reads, 600 * 2 * 4);
  // And the cases are what they claim: the pop-up raises the floor, and a narrower
  // margin gives a lower floor, where the queries went.
  EXPECT_GT(built_130.clearance_floor_m(6500, 2000), planning.clearance_floor_m(6500, 2000) + 100.0);
  EXPECT_LT(built_60.clearance_floor_m(5000, 2500), built_130.clearance_floor_m(5000, 2500));
}

// A map's copies (the flight's, the judge's) share its grids until they change one: a
// threat fused into a copy must leave the map it came from as it was, node for node, and
// what is shared must really be shared (a copy made whole again would pass every other
// test and cost a run its memory: docs/performance.md, "Maps that share their grids").
TEST(EquivalentDigitalMap, ACopyChangedInFlightLeavesTheMapItCameFromAsItWas) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"ridge", 5000, 3000, 900, 1500, 1200}};
  spec.threats = {{"static", 2000, 1000, 300.0, 1.0, 1.0, 1.0, 1.0}};
  const Threat added{"pop-up", 6500, 2000, 700.0, 1.0, 8.0, 8.0, 1.0};
  const Threat buried{"buried", 5000, 3000, 5.0, 1.0, 400.0, 400.0, 3.0};  // raises no node
  const EquivalentDigitalMap planning(spec, 130.0);
  const EquivalentDigitalMap twin(spec, 130.0);  // built alike, never copied
  auto same_nodes = [](const HeightGrid& a, const HeightGrid& b) {
    if (a.columns() != b.columns() || a.rows() != b.rows()) return false;
    for (std::size_t j = 0; j < a.rows(); ++j)
      for (std::size_t i = 0; i < a.columns(); ++i)
        if (std::bit_cast<std::uint64_t>(a.at(i, j)) != std::bit_cast<std::uint64_t>(b.at(i, j))) return false;
    return true;
  };
  auto as_built = [&](const EquivalentDigitalMap& m) {
    return same_nodes(m.ground_grid(), twin.ground_grid()) &&
           same_nodes(m.threat_grid_everywhere(), twin.threat_grid_everywhere()) &&
           same_nodes(m.fused_grid_everywhere(), twin.fused_grid_everywhere()) &&
           same_nodes(m.floor_grid(), twin.floor_grid());
  };

  EquivalentDigitalMap in_flight = planning;
  EXPECT_EQ(&in_flight.ground_grid(), &planning.ground_grid());
  EXPECT_EQ(&in_flight.threat_grid_everywhere(), &planning.threat_grid_everywhere());
  EXPECT_EQ(&in_flight.fused_grid_everywhere(), &planning.fused_grid_everywhere());
  EXPECT_EQ(&in_flight.floor_grid(), &planning.floor_grid());
  in_flight.add_threat(buried);  // its tail writes the threat layer, raises nothing
  EXPECT_NE(&in_flight.threat_grid_everywhere(), &planning.threat_grid_everywhere());
  EXPECT_EQ(&in_flight.fused_grid_everywhere(), &planning.fused_grid_everywhere());
  in_flight.add_threat(added);
  EXPECT_EQ(&in_flight.ground_grid(), &planning.ground_grid());
  EXPECT_NE(&in_flight.fused_grid_everywhere(), &planning.fused_grid_everywhere());
  EXPECT_NE(&in_flight.floor_grid(), &planning.floor_grid());
  EXPECT_TRUE(as_built(planning));

  // The copy's change is real, and is the map built with the threats.
  MapSpec known = spec;
  known.threats.push_back(buried);
  known.threats.push_back(added);
  const EquivalentDigitalMap built(known, 130.0);
  EXPECT_FALSE(same_nodes(in_flight.fused_grid_everywhere(), planning.fused_grid_everywhere()));
  EXPECT_TRUE(same_nodes(in_flight.fused_grid_everywhere(), built.fused_grid_everywhere()));
  EXPECT_TRUE(same_nodes(in_flight.threat_grid_everywhere(), built.threat_grid_everywhere()));
  EXPECT_TRUE(same_nodes(in_flight.floor_grid(), built.floor_grid()));
  // And so are the block summaries the decisions read (a copy made while the summary is
  // rebuilt in place would show here, not in the nodes).
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> x(-100.0, 10100.0), y(-100.0, 6100.0), size(0.0, 1500.0);
  for (int q = 0; q < 300; ++q) {
    const double x0 = x(rng), y0 = y(rng);
    const MapBounds box{x0, x0 + size(rng), y0, y0 + size(rng)};
    ASSERT_EQ(in_flight.fused_grid_everywhere().summary_max_in(box), built.fused_grid_everywhere().summary_max_in(box));
    ASSERT_EQ(in_flight.floor_upper_bound_m(box), built.floor_upper_bound_m(box));
    ASSERT_EQ(planning.fused_grid_everywhere().summary_max_in(box), twin.fused_grid_everywhere().summary_max_in(box));
    ASSERT_EQ(planning.floor_upper_bound_m(box), twin.floor_upper_bound_m(box));
  }
  // A map no other holds changes its grids in place: no copy, the same result.
  EquivalentDigitalMap alone(spec, 130.0);
  const HeightGrid* fused_before = &alone.fused_grid_everywhere();
  const HeightGrid* threat_before = &alone.threat_grid_everywhere();
  const HeightGrid* floor_before = &alone.floor_grid();
  alone.add_threat(buried);
  alone.add_threat(added);
  EXPECT_EQ(&alone.fused_grid_everywhere(), fused_before);
  EXPECT_EQ(&alone.threat_grid_everywhere(), threat_before);
  EXPECT_EQ(&alone.floor_grid(), floor_before);
  EXPECT_TRUE(same_nodes(alone.fused_grid_everywhere(), built.fused_grid_everywhere()));
  EXPECT_TRUE(same_nodes(alone.floor_grid(), built.floor_grid()));

  // The judge's map at another margin shares the layers and dilates its own floor; a
  // threat fused into it later leaves the planning map alone too.
  EquivalentDigitalMap judged = planning.with_lateral_margin(60.0);
  EXPECT_EQ(&judged.fused_grid_everywhere(), &planning.fused_grid_everywhere());
  EXPECT_EQ(&judged.threat_grid_everywhere(), &planning.threat_grid_everywhere());
  EXPECT_EQ(&judged.ground_grid(), &planning.ground_grid());
  EXPECT_GT(planning.clearance_floor_m(5000, 2500), judged.clearance_floor_m(5000, 2500));
  judged.add_threat(added);
  const std::vector<Threat> early{added};
  EXPECT_TRUE(same_nodes(judged.floor_grid(), planning.with_lateral_margin(60.0, early).floor_grid()));
  EXPECT_TRUE(as_built(planning));
  // Without a threat that tops the ground, the fused layer is the ground grid itself, and
  // the first that does gives the map a fused grid of its own, the ground left as it was.
  MapSpec hills = flat_spec();
  hills.peaks = spec.peaks;
  const EquivalentDigitalMap city(hills, 130.0);
  EXPECT_EQ(&city.fused_grid_everywhere(), &city.ground_grid());
  EquivalentDigitalMap city_in_flight = city;
  city_in_flight.add_threat(added);
  EXPECT_NE(&city_in_flight.fused_grid_everywhere(), &city_in_flight.ground_grid());
  EXPECT_EQ(&city_in_flight.ground_grid(), &city.ground_grid());
  EXPECT_TRUE(same_nodes(city.fused_grid_everywhere(), EquivalentDigitalMap(hills, 130.0).ground_grid()));
  MapSpec hills_known = hills;
  hills_known.threats.push_back(added);
  EXPECT_TRUE(same_nodes(city_in_flight.fused_grid_everywhere(),
                         EquivalentDigitalMap(hills_known, 130.0).fused_grid_everywhere()));
  EXPECT_FALSE(same_nodes(city_in_flight.fused_grid_everywhere(), city.fused_grid_everywhere()));
  EXPECT_NE(&planning.fused_grid_everywhere(), &planning.ground_grid());  // its static threat tops the flat
  // And a copy of a copy changed after it keeps what it copied.
  const EquivalentDigitalMap later = in_flight;
  in_flight.add_threat(Threat{"third", 3000, 4500, 800.0, 1.0, 8.0, 8.0, 1.0});
  EXPECT_TRUE(same_nodes(later.fused_grid_everywhere(), built.fused_grid_everywhere()));
  EXPECT_TRUE(same_nodes(later.floor_grid(), built.floor_grid()));
  EXPECT_FALSE(same_nodes(in_flight.fused_grid_everywhere(), built.fused_grid_everywhere()));
}

// The validator's point check asks floor_clears, which stops at the first roof that
// decides: it must answer exactly as z - clearance_floor_m >= need does, roofs side by
// side and nested, a low roof beside a tall one, over a hill.
TEST(EquivalentDigitalMap, FloorClearsAnswersAsTheFloorDoes) {
  MapSpec spec = flat_spec();
  spec.peaks = {{"hill", 2000, 2000, 120, 600, 600}};
  spec.buildings = {
      {"low", {{1000, 1000}, {1300, 1000}, {1300, 1300}, {1000, 1300}}, 40.0},
      {"tall", {{1330, 1000}, {1500, 1000}, {1500, 1200}, {1330, 1200}}, 160.0},
      {"inner", {{1100, 1100}, {1200, 1100}, {1200, 1200}, {1100, 1200}}, 90.0},
      {"l-shape", {{1700, 1700}, {2100, 1700}, {2100, 1800}, {1800, 1800}, {1800, 2100}, {1700, 2100}}, 130.0}};
  const EquivalentDigitalMap map(spec, 30.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(900.0, 2300.0), z(0.0, 260.0), need(0.0, 60.0);
  int clear = 0, blocked_by_a_roof = 0;
  for (int q = 0; q < 20000; ++q) {
    const double x = xy(rng), y = xy(rng), zz = z(rng), n = need(rng);
    const bool expected = zz - map.clearance_floor_m(x, y) >= n;
    ASSERT_EQ(map.floor_clears(x, y, zz, n), expected) << x << ", " << y << ", z " << zz << ", need " << n;
    clear += expected;
    blocked_by_a_roof += !expected && zz - map.floor_grid().bilinear(x, y) >= n;
  }
  // Both answers, and refusals that only a roof decides, were asked.
  EXPECT_GT(clear, 2000);
  EXPECT_GT(blocked_by_a_roof, 500);
}

TEST(EquivalentDigitalMap, ShortfallsAskedForALegAnswerAsTheFloorAtEachPointDoes) {
  // Roofs over a hill and a pop-up fused in flight, so the floor is dilated lazily: the
  // batch reads a map of its own first (nothing filled for it yet) and must give, point
  // for point, max(0, need - (z - clearance_floor_m)) on an identical map, bit for bit.
  // Legs run beyond the map's edges, at heights below, among and above the roofs (where
  // the batch skips roofs), and a NaN coordinate answers as the single query does. At 10 m
  // cells a lazy tile is 320 m wide, so a leg's points read several.
  MapSpec spec = flat_spec();
  spec.resolution_m = 10.0;
  spec.bounds = {0.0, 4000.0, 0.0, 3000.0};
  spec.peaks = {{"hill", 2000, 2000, 120, 600, 600}};
  spec.buildings = {{"low", {{1000, 1000}, {1300, 1000}, {1300, 1300}, {1000, 1300}}, 40.0},
                    {"tall", {{1330, 1000}, {1500, 1000}, {1500, 1200}, {1330, 1200}}, 160.0},
                    {"inner", {{1100, 1100}, {1200, 1100}, {1200, 1200}, {1100, 1200}}, 90.0}};
  const Threat pop{"pop", 3000, 1500, 900, 1, 25, 25, 2};
  EquivalentDigitalMap batch(spec, 30.0), single(spec, 30.0);
  batch.add_threat(pop);
  single.add_threat(pop);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-500.0, 4500.0), y(-500.0, 3500.0), z(0.0, 400.0);
  std::uniform_real_distribution<double> near_roofs(800.0, 1700.0), need(0.0, 80.0);
  std::uniform_int_distribution<int> count(1, 40);
  std::vector<Vec3> points;
  std::vector<double> shortfalls;
  int short_by_a_roof = 0, clear_over_a_roof = 0, on_the_pop_up = 0, nan_is_no_clearance = 0;
  for (int leg = 0; leg < 600; ++leg) {
    const bool among_roofs = leg % 3 == 0;
    const Vec3 a = among_roofs ? Vec3(near_roofs(rng), near_roofs(rng), z(rng)) : Vec3(x(rng), y(rng), z(rng));
    const Vec3 b = leg % 2 ? Vec3(x(rng), y(rng), z(rng)) : Vec3(a + Vec3(300.0, -200.0, 50.0));
    const int n = count(rng);
    const double want = need(rng);
    points.resize(std::size_t(n));
    for (int k = 0; k < n; ++k) points[std::size_t(k)] = a + (double(k) / double(n)) * (b - a);
    // NaN last: it reads the floor everywhere, after which nothing is lazy.
    if (leg >= 590 && leg % 2 == 0) points[std::size_t(n) / 2].x() = std::numeric_limits<double>::quiet_NaN();
    shortfalls.assign(points.size(), -1.0);
    batch.clearance_shortfalls_m(points, want, shortfalls);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec3& p = points[k];
      const double floor = single.clearance_floor_m(p.x(), p.y());
      // The floor's own buildings, found by brute force over all of them, not the index.
      double brute = single.floor_grid().bilinear(p.x(), p.y());
      for (const Building& bd : spec.buildings) {
        if (bd.height_m > brute && distance_to_polygon(horizontal(p), bd.footprint) <= single.lateral_margin_m()) {
          brute = bd.height_m;
        }
      }
      ASSERT_TRUE(brute == floor || (std::isnan(brute) && std::isnan(floor))) << p.x() << ", " << p.y();
      const double expected = MapQuery::clearance_shortfall_m(want - (p.z() - floor));
      ASSERT_EQ(shortfalls[k], expected) << "leg " << leg << " point " << k << " (" << p.x() << ", " << p.y() << ", "
                                         << p.z() << "), need " << want;
      const double grid_only =
          MapQuery::clearance_shortfall_m(want - (p.z() - single.floor_grid().bilinear(p.x(), p.y())));
      nan_is_no_clearance += std::isnan(p.x()) && expected == std::numeric_limits<double>::infinity();
      short_by_a_roof += expected > grid_only;
      clear_over_a_roof += expected == 0.0 && floor >= 40.0 && floor > single.floor_grid().bilinear(p.x(), p.y());
      on_the_pop_up += floor > 300.0;
    }
  }
  // Roofs made shortfalls, points cleared roofs, and legs crossed the pop-up's field.
  EXPECT_GT(short_by_a_roof, 20);
  EXPECT_GT(clear_over_a_roof, 20);
  EXPECT_GT(on_the_pop_up, 5);
  EXPECT_GT(nan_is_no_clearance, 0);  // a NaN floor is never clearance
  // Nothing to ask: nothing written.
  batch.clearance_shortfalls_m({}, 10.0, {});
}

TEST(EquivalentDigitalMap, RejectsAbsurdGrids) {
  MapSpec spec = flat_spec();
  spec.resolution_m = 0.01;
  EXPECT_THROW(EquivalentDigitalMap{spec}, std::invalid_argument);
  spec.resolution_m = -5;
  EXPECT_THROW(EquivalentDigitalMap{spec}, std::invalid_argument);
  spec.resolution_m = 100;
  spec.bounds.x_max_m = spec.bounds.x_min_m;
  EXPECT_THROW(EquivalentDigitalMap{spec}, std::invalid_argument);
}

}  // namespace
}  // namespace uavplan
