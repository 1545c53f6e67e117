#include "uavplan/plot/altitude_profile.hpp"

#include <gtest/gtest.h>

#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan::plot {

namespace {

EquivalentDigitalMap ramp_map() {
  MapSpec spec;
  spec.bounds = {0.0, 10000.0, 0.0, 5000.0};
  spec.resolution_m = 100.0;
  // z1 = scale * (a... ) is awkward for a ramp; a wide peak gives smooth known heights.
  spec.peaks.push_back({"hill", 5000.0, 2500.0, 800.0, 2000.0, 2000.0});
  spec.buildings.push_back({"tower", {{7000.0, 2000.0}, {7400.0, 2000.0}, {7400.0, 3000.0}, {7000.0, 3000.0}}, 1500.0});
  return EquivalentDigitalMap(spec);
}

}  // namespace

TEST(AltitudeProfile, SamplesEveryStepAndEndsAtTheHorizontalLength) {
  const auto map = ramp_map();
  const std::vector<Vec3> path{
      {1000.0, 2500.0, 900.0}, {4000.0, 2500.0, 1200.0}, {4000.0, 2500.0, 1300.0}, {9000.0, 2500.0, 1000.0}};
  const AltitudeProfile p = sample_altitude_profile(map, path, 50.0);
  ASSERT_GT(p.size(), 150u);
  EXPECT_DOUBLE_EQ(p.distance_m.front(), 0.0);
  EXPECT_NEAR(p.distance_m.back(), 8000.0, 1e-9);
  for (std::size_t k = 1; k < p.size(); ++k) {
    EXPECT_GE(p.distance_m[k], p.distance_m[k - 1]);
    EXPECT_LE(p.distance_m[k] - p.distance_m[k - 1], 50.0 + 1e-9);
  }
  ASSERT_EQ(p.vertex_distance_m.size(), path.size());
  EXPECT_NEAR(p.vertex_distance_m[1], 3000.0, 1e-9);
  EXPECT_NEAR(p.vertex_distance_m[2], 3000.0, 1e-9);  // the vertical leg adds nothing
  EXPECT_DOUBLE_EQ(p.altitude_m.back(), 1000.0);
}

TEST(AltitudeProfile, EquivalentHeightIncludesBuildingsAndGroundDoesNot) {
  const auto map = ramp_map();
  const std::vector<Vec3> path{{6000.0, 2500.0, 1600.0}, {8000.0, 2500.0, 1600.0}};
  const AltitudeProfile p = sample_altitude_profile(map, path, 100.0);
  bool over_tower = false;
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_GE(p.equivalent_m[k], p.ground_m[k] - 1e-9);
    if (p.distance_m[k] > 1100.0 && p.distance_m[k] < 1300.0) {
      over_tower = true;
      EXPECT_DOUBLE_EQ(p.equivalent_m[k], 1500.0);
      EXPECT_LT(p.ground_m[k], 1500.0);
    }
  }
  EXPECT_TRUE(over_tower);
}

TEST(AltitudeProfile, DistanceAlongPathFindsTheNearestPoint) {
  const std::vector<Vec3> path{{0.0, 0.0, 0.0}, {1000.0, 0.0, 0.0}, {1000.0, 1000.0, 0.0}};
  EXPECT_NEAR(distance_along_path_m(path, {500.0, 10.0}), 500.0, 1e-9);
  EXPECT_NEAR(distance_along_path_m(path, {1010.0, 400.0}), 1400.0, 1e-9);
  EXPECT_NEAR(distance_along_path_m(path, {-50.0, -50.0}), 0.0, 1e-9);
}

TEST(AltitudeProfile, EmptyPathGivesEmptyProfile) {
  const auto map = ramp_map();
  EXPECT_EQ(sample_altitude_profile(map, {}, 10.0).size(), 0u);
}

}  // namespace uavplan::plot
