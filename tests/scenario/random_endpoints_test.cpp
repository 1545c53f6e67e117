#include "uavplan/scenario/random_endpoints.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "uavplan/core/input_error.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

// Flat ground at the datum, one 300 m tower on [2000, 3000] x [2000, 2600] and a no-fly
// circle of 800 m at (1000, 4000): every distance below is the test's own arithmetic.
constexpr const char* world_yaml = R"(
map:
  bounds: {x_min_m: 0, x_max_m: 5000, y_min_m: 0, y_max_m: 5000}
  resolution_m: 50
  buildings:
    - {x_m: 2500, y_m: 2300, width_m: 1000, depth_m: 600, height_m: 300}
  no_fly_zones:
    - circle: {x_m: 1000, y_m: 4000, radius_m: 800}
vehicle: {min_leg_length_m: 200}
start: {x_m: 200, y_m: 200, z_m: 100}
goal: {x_m: 4800, y_m: 4800, z_m: 100}
)";

struct World {
  Scenario scenario = load_scenario_text(world_yaml, "endpoints.yaml");
  std::shared_ptr<const EquivalentDigitalMap> map = shared_planning_map(scenario);
  TrajectoryValidator validator{*map, scenario.vehicle};
};

double distance_to_tower(const Vec3& p) {
  const double dx = std::max({2000.0 - p.x(), 0.0, p.x() - 3000.0});
  const double dy = std::max({2000.0 - p.y(), 0.0, p.y() - 2600.0});
  return std::hypot(dx, dy);
}

TEST(RandomEndpoints, PairsAreClearOfGroundTowerAndZoneAndFarApart) {
  const World w;
  const VehicleLimits& v = w.scenario.vehicle;
  const RandomEndpointOptions o{.count = 60, .seed = 7};
  const auto pairs = random_endpoint_pairs(*w.map, w.validator, v, o);
  ASSERT_EQ(pairs.size(), 60u);
  const double margin = v.certified_lateral_margin_m();
  const double lowest = v.min_clearance_m + v.tracking_tolerance_m;
  std::size_t near_tower = 0;
  for (const EndpointPair& pair : pairs) {
    EXPECT_GE(std::hypot(pair.goal.x() - pair.start.x(), pair.goal.y() - pair.start.y()), 0.4 * 5000.0);
    for (const Vec3& p : {pair.start, pair.goal}) {
      EXPECT_GE(p.x(), v.tracking_tolerance_m);
      EXPECT_LE(p.x(), 5000.0 - v.tracking_tolerance_m);
      EXPECT_GE(p.y(), v.tracking_tolerance_m);
      EXPECT_LE(p.y(), 5000.0 - v.tracking_tolerance_m);
      EXPECT_GE(p.z(), lowest + o.min_height_m - 1e-9);
      // Within the margin of the tower the floor is the roof.
      if (distance_to_tower(p) <= margin) {
        ++near_tower;
        EXPECT_GE(p.z(), 300.0 + lowest + o.min_height_m - 1e-6) << p.transpose();
      } else if (distance_to_tower(p) > margin + 100.0) {
        // Away from it (beyond two cells of the grid) the floor is the flat ground.
        EXPECT_LE(p.z(), lowest + o.max_height_m + 1e-9) << p.transpose();
      }
      EXPECT_GT(std::hypot(p.x() - 1000.0, p.y() - 4000.0), 800.0 + margin) << p.transpose();
    }
  }
  // 4 % of the map is tower plus margin; 120 endpoints should not all miss it by chance
  // (the roof case above must be exercised): with this seed some land there.
  EXPECT_GT(near_tower, 0u);
}

TEST(RandomEndpoints, TheSameSeedGivesTheSamePairsAndAnotherSeedOthers) {
  const World w;
  const auto a = random_endpoint_pairs(*w.map, w.validator, w.scenario.vehicle, {.count = 10, .seed = 3});
  const auto b = random_endpoint_pairs(*w.map, w.validator, w.scenario.vehicle, {.count = 10, .seed = 3});
  const auto c = random_endpoint_pairs(*w.map, w.validator, w.scenario.vehicle, {.count = 10, .seed = 4});
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(c.size(), 10u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_EQ(a[i].goal, b[i].goal);
  }
  EXPECT_NE(a[0].start, c[0].start);
}

TEST(RandomEndpoints, AMapWithNoRoomIsAClearError) {
  const World w;
  // Pairs farther apart than the map's diagonal cannot exist.
  try {
    random_endpoint_pairs(*w.map, w.validator, w.scenario.vehicle,
                          {.count = 5, .seed = 1, .min_distance_fraction = 1.5, .attempts_per_pair = 50});
    FAIL() << "pairs 7.5 km apart were placed on a 5 km map";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "count");
    EXPECT_NE(e.reason().find("could place only 0 of 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavplan
