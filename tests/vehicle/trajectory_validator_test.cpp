#include "uavplan/vehicle/trajectory_validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// A 10 x 6 km flat area at the datum with one sharp ridge of buildings, one no-fly zone
// and a ceiling, so that each constraint can be broken alone.
class ValidatorTest : public ::testing::Test {
 protected:
  static MapSpec world() {
    MapSpec spec;
    spec.bounds = {0, 10000, 0, 6000};
    spec.resolution_m = 100;
    spec.buildings = {{"wall", {{5000, 0}, {5020, 0}, {5020, 2000}, {5000, 2000}}, 300.0}};
    NoFlyZone zone;
    zone.name = "airfield";
    zone.shape = NoFlyZone::Shape::Circle;
    zone.centre = {8000, 4000};
    zone.radius_m = 500;
    zone.floor_m = 0;
    zone.ceiling_m = 400;
    spec.no_fly_zones = {zone};
    return spec;
  }
  static VehicleLimits limits() {
    VehicleLimits v;
    v.min_leg_length_m = 500;
    v.min_clearance_m = 40;
    v.max_turn_rad = 60 * deg;
    v.max_climb_rad = 30 * deg;
    v.ceiling = {Ceiling::Reference::AboveDatum, 800};
    return v;
  }
  EquivalentDigitalMap map_{world()};
  VehicleLimits limits_ = limits();
  TrajectoryValidator validator_{map_, limits_};

  ValidationReport check(const std::vector<Vec3>& pts,
                         std::optional<double> range = std::nullopt) const {
    return validator_.validate(pts, range);
  }
};

TEST_F(ValidatorTest, FeasibleTrajectoryPasses) {
  // South of nothing, over the wall's end at y > 2000, well clear of the zone.
  const std::vector<Vec3> pts{{1000, 3000, 200}, {3000, 3000, 200}, {5000, 3500, 200},
                              {7000, 3000, 200}, {9000, 2500, 250}};
  const auto report = check(pts, 20000.0);
  EXPECT_TRUE(report.feasible()) << report.violations.size();
  EXPECT_NEAR(report.length_m, polyline_length_m(pts), 1e-9);
  EXPECT_NEAR(report.min_clearance_m, 200.0, 1e-9);
}

TEST_F(ValidatorTest, ClearanceIsSampledAlongSegmentsNotOnlyAtWaypoints) {
  // Both waypoints are far from the 20 m thick wall; only the segment between crosses it.
  const std::vector<Vec3> pts{{3000, 1000, 200}, {7000, 1000, 200}};
  const auto report = check(pts);
  ASSERT_EQ(report.count(ViolationKind::Clearance), 1u);
  const Violation& v = report.violations.front();
  EXPECT_EQ(v.segment, 0u);
  EXPECT_NEAR(v.where.x(), 5010, 15);
  EXPECT_NEAR(v.amount, 300 + 40 - 200, 1e-9);  // wall top + h_min - altitude
  EXPECT_FALSE(validator_.segment_ok(pts[0], pts[1]));
  EXPECT_TRUE(validator_.point_ok(pts[0]));
  EXPECT_TRUE(validator_.point_ok(pts[1]));
}

TEST_F(ValidatorTest, MinLegLengthExceptLast) {
  const std::vector<Vec3> pts{{1000, 3000, 200}, {1300, 3000, 200}, {2300, 3000, 200},
                              {2400, 3000, 200}};
  const auto report = check(pts);
  ASSERT_EQ(report.count(ViolationKind::MinLegLength), 1u);  // the last short leg is exempt
  EXPECT_EQ(report.violations.front().segment, 0u);
  EXPECT_NEAR(report.violations.front().amount, 200.0, 1e-9);
  EXPECT_EQ(validator_.validate(pts, std::nullopt, false).count(ViolationKind::MinLegLength), 2u);
}

TEST_F(ValidatorTest, MaxRange) {
  const std::vector<Vec3> pts{{1000, 3000, 200}, {4000, 3000, 200}};
  EXPECT_TRUE(check(pts, 3000.0).feasible());
  const auto report = check(pts, 2500.0);
  ASSERT_EQ(report.count(ViolationKind::MaxRange), 1u);
  EXPECT_NEAR(report.violations.front().amount, 500.0, 1e-9);
}

TEST_F(ValidatorTest, TurnLimitUsesHorizontalProjection) {
  const double ok = 59 * deg, bad = 61 * deg;
  const Vec3 a{1000, 3000, 200}, b{2000, 3000, 200};
  const Vec3 c_ok = b + 1000 * Vec3(std::cos(ok), std::sin(ok), 0);
  const Vec3 c_bad = b + 1000 * Vec3(std::cos(bad), std::sin(bad), 0);
  EXPECT_TRUE(check({a, b, c_ok}).feasible());
  const auto report = check({a, b, c_bad});
  ASSERT_EQ(report.count(ViolationKind::Turn), 1u);
  EXPECT_EQ(report.violations.front().segment, 1u);
  EXPECT_NEAR(report.violations.front().amount, 1 * deg, 1e-9);
  EXPECT_NEAR(TrajectoryValidator::turn_angle_rad(a, b, c_bad), bad, 1e-12);
}

TEST_F(ValidatorTest, ClimbLimit) {
  const Vec3 a{1000, 3000, 100};  // low enough that the climb stays under the ceiling
  const Vec3 ok{2000, 3000, 100 + 1000 * std::tan(29 * deg)};
  const Vec3 bad{2000, 3000, 100 + 1000 * std::tan(31 * deg)};
  EXPECT_TRUE(check({a, ok}).feasible());
  const auto report = check({a, bad});
  ASSERT_EQ(report.count(ViolationKind::Climb), 1u);
  EXPECT_NEAR(report.violations.front().amount, 1 * deg, 1e-9);
  // A dive is limited the same way.
  EXPECT_EQ(check({bad, {3000, 3000, 100}}).count(ViolationKind::Climb), 1u);
}

TEST_F(ValidatorTest, NoFlyZoneHonoursAltitudeBand) {
  const std::vector<Vec3> through{{6000, 4000, 300}, {10000, 4000, 300}};
  const auto report = check(through);
  ASSERT_EQ(report.count(ViolationKind::NoFlyZone), 1u);
  EXPECT_NEAR(report.violations.front().amount, 1000.0, 30.0);  // length flown inside
  // Above the zone's ceiling (400 m) the same ground track is allowed.
  EXPECT_TRUE(check({{6000, 4000, 500}, {10000, 4000, 500}}).feasible());
}

TEST_F(ValidatorTest, CeilingAboveDatumAndAboveGround) {
  const auto report = check({{1000, 3000, 200}, {3000, 3000, 850}});
  ASSERT_EQ(report.count(ViolationKind::Ceiling), 1u);
  EXPECT_NEAR(report.violations.front().amount, 50.0, 1e-9);

  VehicleLimits agl = limits_;
  agl.ceiling = {Ceiling::Reference::AboveGround, 150};
  const TrajectoryValidator v(map_, agl);
  EXPECT_FALSE(v.point_ok({1000, 3000, 200}));
  EXPECT_TRUE(v.point_ok({1000, 3000, 120}));
}

TEST_F(ValidatorTest, OutOfBoundsNonFiniteAndTooFewPoints) {
  EXPECT_EQ(check({{9000, 3000, 200}, {11000, 3000, 200}}).count(ViolationKind::OutOfBounds), 1u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check({{1000, 3000, 200}, {nan, 3000, 200}}).count(ViolationKind::NonFinite), 1u);
  EXPECT_EQ(check({{1000, 3000, 200}}).count(ViolationKind::TooFewPoints), 1u);
  EXPECT_EQ(check({}).count(ViolationKind::TooFewPoints), 1u);
}

TEST_F(ValidatorTest, EveryViolationIsReported) {
  // One trajectory breaking four constraints at once: the report lists each.
  const std::vector<Vec3> pts{{3000, 1000, 200}, {3100, 1000, 200}, {7000, 1000, 200},
                              {7000, 4000, 900}};
  const auto report = check(pts, 3000.0);
  EXPECT_EQ(report.count(ViolationKind::MinLegLength), 1u);
  EXPECT_EQ(report.count(ViolationKind::Clearance), 1u);
  EXPECT_EQ(report.count(ViolationKind::Turn), 1u);
  EXPECT_EQ(report.count(ViolationKind::Ceiling), 1u);
  EXPECT_EQ(report.count(ViolationKind::MaxRange), 1u);
}

// A map source that has lost its data: every height is NaN.
class NanMap final : public MapQuery {
 public:
  const MapBounds& bounds() const override { return bounds_; }
  double resolution_m() const override { return 100.0; }
  double ground_height_m(double, double) const override { return std::nan(""); }
  double obstacle_height_m(double, double) const override { return std::nan(""); }
  double threat_probability(const Vec3&) const override { return 0.0; }
  const NoFlyZone* no_fly_zone_at(const Vec3&) const override { return nullptr; }

 private:
  MapBounds bounds_{0, 1000, 0, 1000};
};

TEST(TrajectoryValidator, AbsurdCoordinatesAreReportedNotSampledForever) {
  const NanMap map;  // any map: the segment leaves it at once
  const VehicleLimits limits;
  const TrajectoryValidator validator(map, limits);
  const auto report = validator.validate(std::vector<Vec3>{{100, 100, 500}, {1e300, 100, 500}}, std::nullopt);
  EXPECT_GE(report.count(ViolationKind::OutOfBounds), 1u);
  EXPECT_THROW(TrajectoryValidator(map, limits, ValidatorOptions{0.0}), std::invalid_argument);
}

TEST(ValidationReport, OnlyTheValidatorMakesAReportFeasible) {
  const ValidationReport unfilled;
  EXPECT_TRUE(unfilled.violations.empty());
  EXPECT_FALSE(unfilled.feasible());
}

TEST(TrajectoryValidator, NanHeightsAreViolationsNotClearance) {
  const NanMap map;
  const VehicleLimits limits;
  const TrajectoryValidator validator(map, limits);
  EXPECT_FALSE(validator.point_ok({100, 100, 500}));
  EXPECT_FALSE(validator.segment_ok({100, 100, 500}, {900, 100, 500}));
  const auto report = validator.validate(std::vector<Vec3>{{100, 100, 500}, {900, 100, 500}}, std::nullopt);
  EXPECT_EQ(report.count(ViolationKind::Clearance), 1u);
}

}  // namespace
}  // namespace uavplan
