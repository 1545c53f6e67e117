#include "uavplan/vehicle/trajectory_validator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/path/flyable_path.hpp"

namespace uavplan {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

Building box_building(const char* name, double x0, double y0, double x1, double y1, double h) {
  return {name, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, h};
}

// A 10 x 6 km flat area at the datum with a thin 300 m wall, a 300 m pillar, a circular
// zone from the ground, a square zone floating between 200 and 400 m and a ceiling, so
// that each constraint can be broken alone (SPEC §4 and §4.1).
class ValidatorTest : public ::testing::Test {
 protected:
  static MapSpec world() {
    MapSpec spec;
    spec.bounds = {0, 10000, 0, 6000};
    spec.resolution_m = 100;
    spec.buildings = {box_building("wall", 5000, 0, 5020, 2000, 300.0)};
    NoFlyZone airfield;
    airfield.name = "airfield";
    airfield.shape = NoFlyZone::Shape::Circle;
    airfield.centre = {8000, 5200};
    airfield.radius_m = 500;
    airfield.floor_m = 0;
    airfield.ceiling_m = 400;
    NoFlyZone band;
    band.name = "band";
    band.shape = NoFlyZone::Shape::Polygon;
    band.polygon = {{7000, 2500}, {8000, 2500}, {8000, 3500}, {7000, 3500}};
    band.floor_m = 200;
    band.ceiling_m = 400;
    spec.no_fly_zones = {airfield, band};
    return spec;
  }
  static VehicleLimits limits() {
    VehicleLimits v;
    v.speed_mps = 50;
    v.max_yaw_rate_radps = 0.2;
    v.max_pitch_rate_radps = 0.2;
    v.min_leg_length_m = 500;
    v.min_clearance_m = 40;
    v.min_lateral_clearance_m = 20;
    v.tracking_tolerance_m = 5;
    v.max_turn_rad = 60 * deg;
    v.max_climb_rad = 30 * deg;
    v.ceiling = {Ceiling::Reference::AboveDatum, 800};
    return v;
  }
  VehicleLimits limits_ = limits();
  EquivalentDigitalMap map_{world(), limits_.certified_lateral_margin_m()};
  TrajectoryValidator validator_{map_, limits_};

  ValidationReport check(const std::vector<Vec3>& pts, std::optional<double> range = std::nullopt) const {
    return validator_.validate(pts, range);
  }
  static void expect_only(const ValidationReport& r, ViolationKind kind) {
    ASSERT_EQ(r.violations.size(), 1u) << "expected exactly one " << to_string(kind);
    EXPECT_EQ(r.violations.front().kind, kind) << to_string(r.violations.front().kind);
  }
};

TEST_F(ValidatorTest, FeasibleTrajectoryPasses) {
  const std::vector<Vec3> pts{
      {1000, 3000, 200}, {3000, 3000, 200}, {5000, 3500, 200}, {6500, 4200, 200}, {9000, 4000, 450}};
  const auto report = check(pts, 20000.0);
  EXPECT_TRUE(report.feasible()) << report.violations.size();
  // The flown length is the flyable path's: shorter than the polyline by the fillets.
  EXPECT_LT(report.length_m, polyline_length_m(pts));
  EXPECT_GT(report.length_m, polyline_length_m(pts) - 100.0);
  // Exact on the legs; on the fillets an upper bound within the arc tolerance.
  EXPECT_NEAR(report.min_clearance_m, 200.0, PieceQuery::arc_tolerance_m);
  EXPECT_LE(report.min_clearance_m, 200.0);
}

TEST_F(ValidatorTest, ClearanceIsExactAlongSegmentsNotOnlyAtWaypoints) {
  // Both waypoints are far from the 20 m thick wall; only the segment between crosses it.
  const std::vector<Vec3> over{{3000, 1000, 340}, {7000, 1000, 340}};
  const auto report = check(over);
  expect_only(report, ViolationKind::Clearance);
  const Violation& v = report.violations.front();
  EXPECT_EQ(v.segment, 0u);
  EXPECT_NEAR(v.where.x(), 5010, 35);
  // Wall top + h_min + tracking tolerance - altitude.
  EXPECT_NEAR(v.amount, 300 + 40 + 5 - 340, 1e-9);
  EXPECT_FALSE(validator_.segment_ok(over[0], over[1]));
  EXPECT_TRUE(validator_.point_ok(over[0]));
  EXPECT_TRUE(validator_.point_ok(over[1]));
  // The twin 6 m higher clears by a metre.
  EXPECT_TRUE(check({{3000, 1000, 346}, {7000, 1000, 346}}).feasible());
}

TEST_F(ValidatorTest, LateralClearanceAtAWall) {
  // Parallel to the wall's west face (x = 5000) at 200 m, below its top: 20 m away is
  // inside the 25 m certified margin (20 m lateral + 5 m tracking tolerance).
  const auto close = check({{4980, 2500, 200}, {4980, 100, 200}});
  expect_only(close, ViolationKind::LateralClearance);
  EXPECT_NEAR(close.violations.front().amount, 5.0, 1e-6);
  EXPECT_FALSE(validator_.point_ok({4980, 1000, 200}));
  // 26 m away passes, and so does a pass above the wall's top by h_min + tolerance.
  EXPECT_TRUE(check({{4974, 2500, 200}, {4974, 100, 200}}).feasible());
  EXPECT_TRUE(check({{4980, 2500, 346}, {4980, 100, 346}}).feasible());

  // A flown track is judged with the bare 20 m: 22 m passes, 18 m does not.
  const EquivalentDigitalMap bare(world(), limits_.min_lateral_clearance_m);
  const TrajectoryValidator flown(bare, limits_, {PathModel::Polyline});
  EXPECT_TRUE(flown.validate(std::vector<Vec3>{{4978, 2500, 200}, {4978, 100, 200}}, std::nullopt).feasible());
  const auto near_wall = flown.validate(std::vector<Vec3>{{4982, 2500, 200}, {4982, 100, 200}}, std::nullopt);
  expect_only(near_wall, ViolationKind::LateralClearance);
  EXPECT_NEAR(near_wall.violations.front().amount, 2.0, 1e-6);
}

TEST_F(ValidatorTest, MinLegLengthExceptLast) {
  const std::vector<Vec3> pts{{1000, 3000, 200}, {1300, 3000, 200}, {2300, 3000, 200}, {2400, 3000, 200}};
  const auto report = check(pts);
  expect_only(report, ViolationKind::MinLegLength);  // the last short leg is exempt
  EXPECT_EQ(report.violations.front().segment, 0u);
  EXPECT_NEAR(report.violations.front().amount, 200.0, 1e-9);
  ValidationScope last_leg_counts;
  last_leg_counts.last_leg_may_be_short = false;
  EXPECT_EQ(validator_.validate(pts, last_leg_counts).count(ViolationKind::MinLegLength), 2u);
  EXPECT_TRUE(check({{1000, 3000, 200}, {1500, 3000, 200}, {2500, 3000, 200}}).feasible());
}

TEST_F(ValidatorTest, MaxRange) {
  const std::vector<Vec3> pts{{1000, 3000, 200}, {4000, 3000, 200}};
  EXPECT_TRUE(check(pts, 3000.0).feasible());
  const auto report = check(pts, 2500.0);
  expect_only(report, ViolationKind::MaxRange);
  EXPECT_NEAR(report.violations.front().amount, 500.0, 1e-9);
}

TEST_F(ValidatorTest, TurnLimitUsesHorizontalProjection) {
  const double ok = 59 * deg, bad = 61 * deg;
  const Vec3 a{1000, 3000, 200}, b{2000, 3000, 200};
  const Vec3 c_ok = b + 1000 * Vec3(std::cos(ok), std::sin(ok), 0);
  const Vec3 c_bad = b + 1000 * Vec3(std::cos(bad), std::sin(bad), 0);
  EXPECT_TRUE(check({a, b, c_ok}).feasible());
  const auto report = check({a, b, c_bad});
  expect_only(report, ViolationKind::Turn);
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
  expect_only(report, ViolationKind::Climb);
  EXPECT_NEAR(report.violations.front().amount, 1 * deg, 1e-9);
  // A dive is limited the same way.
  EXPECT_EQ(check({bad, {3000, 3000, 100}}).count(ViolationKind::Climb), 1u);
}

TEST_F(ValidatorTest, ClimbOnAFilletIsSteeperThanOnItsLegs) {
  // Two legs climbing at 28 deg with a 60 deg turn between them: the fillet flies the
  // same height gain over a shorter horizontal arc (by tan(30)/(pi/6) = 1.103), so it
  // climbs at 30.4 deg although both legs are within the 30 deg limit.
  auto climbing = [](double climb) {
    const double g = std::tan(climb);
    const Vec3 a{1000, 1000, 50}, b{1600, 1000, 50 + 600 * g};
    const Vec3 c = b + Vec3(600 * std::cos(60 * deg), 600 * std::sin(60 * deg), 600 * g);
    return std::vector<Vec3>{a, b, c};
  };
  const auto report = check(climbing(28 * deg));
  expect_only(report, ViolationKind::Climb);
  EXPECT_EQ(report.violations.front().segment, 0u);
  EXPECT_TRUE(check(climbing(26 * deg)).feasible());
  // As a polyline (a flown track) the same points only have their legs' 28 deg.
  const EquivalentDigitalMap bare(world(), limits_.min_lateral_clearance_m);
  const TrajectoryValidator flown(bare, limits_, {PathModel::Polyline});
  EXPECT_TRUE(flown.validate(climbing(28 * deg), std::nullopt).feasible());
}

TEST_F(ValidatorTest, FilletThatClipsAPillarWhileBothLegsClear) {
  // A 60 deg left turn at (3000, 4000): the fillet (radius 312.5 m) cuts inside the corner
  // by 312.5 (1 / cos 30 - 1) = 48 m on the bisector. A 10 m pillar there, 300 m tall, is
  // 42 m from either leg (clear of the 25 m margin) but right under the fillet.
  const Vec3 a{1500, 4000, 200}, b{3000, 4000, 200};
  const Vec3 c = b + 1500 * Vec3(std::cos(60 * deg), std::sin(60 * deg), 0);
  const Vec2 inside = Vec2(std::cos(120 * deg), std::sin(120 * deg));  // bisector, inwards
  const Vec2 spot = horizontal(b) + 48.4 * inside;
  auto with_pillar = [&](double height) {
    MapSpec spec = world();
    spec.buildings.push_back(box_building("pillar", spot.x() - 5, spot.y() - 5, spot.x() + 5, spot.y() + 5, height));
    return spec;
  };
  const EquivalentDigitalMap tall(with_pillar(300.0), limits_.certified_lateral_margin_m());
  const TrajectoryValidator v(tall, limits_);
  EXPECT_TRUE(v.segment_ok(a, b));
  EXPECT_TRUE(v.segment_ok(b, c));
  EXPECT_FALSE(v.corner_ok(a, b, c));
  const auto report = v.validate(std::vector<Vec3>{a, b, c}, std::nullopt);
  expect_only(report, ViolationKind::Clearance);
  EXPECT_NEAR((horizontal(report.violations.front().where) - spot).norm(), 0.0, 8.0);

  const EquivalentDigitalMap low(with_pillar(150.0), limits_.certified_lateral_margin_m());
  const TrajectoryValidator v_low(low, limits_);
  EXPECT_TRUE(v_low.corner_ok(a, b, c));
  EXPECT_TRUE(v_low.validate(std::vector<Vec3>{a, b, c}, std::nullopt).feasible());
}

TEST_F(ValidatorTest, FilletThatClipsATerrainPeakWhileBothLegsClear) {
  // The same corner over a sharp natural peak (eq. 9, 20 m decay) on a 10 m grid, centred
  // where the fillet cuts the corner most: 300 m tall it breaks the fillet's clearance,
  // while at the legs (42 m away, 17 m beyond the 25 m margin) it has fallen to 146 m. The
  // map bounds the peak over each cell, so on its steep flanks it reads up to 32 m higher
  // (178 m at the legs' margin): the legs fly at 230 m.
  const Vec3 a{1500, 4000, 230}, b{3000, 4000, 230};
  const Vec3 c = b + 1500 * Vec3(std::cos(60 * deg), std::sin(60 * deg), 0);
  const Vec2 spot = horizontal(b) + 48.4 * Vec2(std::cos(120 * deg), std::sin(120 * deg));
  auto peak_map = [&](double height) {
    MapSpec spec;
    spec.bounds = {0, 5000, 2000, 6000};
    spec.resolution_m = 10;
    spec.peaks = {{"needle", spot.x(), spot.y(), height, 20, 20}};
    return EquivalentDigitalMap(spec, limits_.certified_lateral_margin_m());
  };
  const EquivalentDigitalMap tall = peak_map(300.0);
  const TrajectoryValidator v(tall, limits_);
  EXPECT_TRUE(v.segment_ok(a, b));
  EXPECT_TRUE(v.segment_ok(b, c));
  EXPECT_FALSE(v.corner_ok(a, b, c));
  expect_only(v.validate(std::vector<Vec3>{a, b, c}, std::nullopt), ViolationKind::Clearance);
  const EquivalentDigitalMap low = peak_map(150.0);
  EXPECT_TRUE(TrajectoryValidator(low, limits_).validate(std::vector<Vec3>{a, b, c}, std::nullopt).feasible());
}

// corner_ok settles most corners with one bound of the floor over the triangle of the
// half legs, and checks the pieces one by one only where that bound cannot tell. Over
// random corners among hills, walls and zones its verdict must be the pieces' own, the
// pieces must lie over that triangle (measured here by sampling them), and an accepted
// corner must keep the clearance everywhere along its pieces (measured here too).
TEST_F(ValidatorTest, ACornerSettledAtOnceHasThePiecesOwnVerdict) {
  MapSpec spec = world();
  spec.peaks = {{"hill", 3000, 3000, 450, 900, 700}, {"knoll", 6500, 1500, 250, 400, 400}};
  spec.buildings.push_back(box_building("tower", 2000, 1000, 2040, 1040, 380.0));
  const EquivalentDigitalMap map(spec, limits_.certified_lateral_margin_m());
  const TrajectoryValidator v(map, limits_);
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> ux(1500, 8500), uy(1000, 5000), uz(60, 760), ulen(400, 2200),
      uturn(-65 * deg, 65 * deg), uheading(-std::numbers::pi, std::numbers::pi), ugrade(-0.35, 0.35);
  const double decide_at = length_tolerance_m - v.required_clearance_m() - 2.0 * PieceQuery::arc_tolerance_m;
  int accepted = 0, rejected = 0, settled_by_bound = 0, near_ground_accepted = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const Vec3 b{ux(rng), uy(rng), uz(rng)};
    const double h0 = uheading(rng), h1 = h0 + uturn(rng), l0 = ulen(rng), l1 = ulen(rng);
    const Vec3 a = b - Vec3(l0 * std::cos(h0), l0 * std::sin(h0), l0 * ugrade(rng));
    const Vec3 c = b + Vec3(l1 * std::cos(h1), l1 * std::sin(h1), l1 * ugrade(rng));
    const bool verdict = v.corner_ok(a, b, c);
    // The pieces' own verdict, as corner_ok defines it.
    bool pieces_ok = v.turn_ok(a, b, c);
    const CornerExtent e = corner_extent(a, b, c, v.radii());
    const double half = 0.5 * std::min((horizontal(b) - horizontal(a)).norm(), (horizontal(c) - horizontal(b)).norm());
    if (pieces_ok && std::max(e.tangent_m, e.transition_m) > half + length_tolerance_m) pieces_ok = false;
    std::array<PathPiece, max_corner_pieces> pieces;
    const std::size_t count = pieces_ok ? corner_pieces(0.5 * (a + b), b, 0.5 * (b + c), v.radii(), pieces) : 0;
    const Vec2 p = 0.5 * (horizontal(a) + horizontal(b)), q = horizontal(b), r = 0.5 * (horizontal(b) + horizontal(c));
    const MapBounds triangle_box{std::min({p.x(), q.x(), r.x()}) - 1.0, std::max({p.x(), q.x(), r.x()}) + 1.0,
                                 std::min({p.y(), q.y(), r.y()}) - 1.0, std::max({p.y(), q.y(), r.y()}) + 1.0};
    double z_low = std::numeric_limits<double>::infinity();
    double least_clearance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < count; ++k) {
      const PathPiece& piece = pieces[k];
      if (!piece.is_arc() && piece.z.c2 == 0.0) continue;
      const double grade = std::max(std::abs(piece.grade_at(0.0)), std::abs(piece.grade_at(1.0)));
      pieces_ok = pieces_ok && std::atan(grade) <= limits_.max_climb_rad + angle_tolerance_rad && v.piece_ok(piece);
      for (int i = 0; i <= 400; ++i) {
        const Vec3 s = piece.at(i / 400.0);
        EXPECT_TRUE(triangle_box.contains(s.x(), s.y())) << "trial " << trial << ": a piece leaves the triangle";
        z_low = std::min(z_low, s.z());
        least_clearance = std::min(least_clearance, s.z() - map.clearance_floor_m(s.x(), s.y()));
      }
    }
    ASSERT_EQ(verdict, pieces_ok) << "trial " << trial;
    if (!verdict) {
      ++rejected;
      continue;
    }
    ++accepted;
    if (count > 0) { EXPECT_GE(least_clearance, v.required_clearance_m() - 1e-3) << "trial " << trial; }
    if (map.floor_upper_bound_m(triangle_box) - z_low <= decide_at - 1.0) {
      ++settled_by_bound;
    } else {
      ++near_ground_accepted;
    }
  }
  // Both ways of deciding were taken, and both verdicts occur.
  EXPECT_GT(rejected, 100);
  EXPECT_GT(settled_by_bound, 100);
  EXPECT_GT(near_ground_accepted, 20);
}

TEST_F(ValidatorTest, ACornerWhoseArcIsSteeperThanItsLegsIsRefused) {
  // Both legs climb at the same grade g under the 30 deg limit, so there is no pitch
  // transition; but the fillet of a 60 deg turn flies 2T of the legs' horizontal length
  // as R theta, so its grade is g tan(30 deg) / (pi / 6) = 1.103 g (own arithmetic). At
  // g = 0.55 (28.8 deg) the arc climbs at 31.2 deg; at g = 0.50 it climbs at 28.9 deg.
  // Open ground far below: only the climb can refuse this corner.
  auto corner_at_grade = [](double g) {
    const double len = 450.0, t = 60 * deg;
    const Vec3 a{1500, 4000, 100}, b = a + Vec3(len, 0, g * len);
    const Vec3 c = b + Vec3(len * std::cos(t), len * std::sin(t), g * len);
    return std::array<Vec3, 3>{a, b, c};
  };
  const double factor = std::tan(30 * deg) / (30 * deg);
  ASSERT_GT(std::atan(0.55 * factor), limits_.max_climb_rad + angle_tolerance_rad);
  ASSERT_LT(std::atan(0.50 * factor), limits_.max_climb_rad);
  const auto steep = corner_at_grade(0.55), gentle = corner_at_grade(0.50);
  EXPECT_TRUE(validator_.climb_ok(steep[0], steep[1]));
  EXPECT_TRUE(validator_.climb_ok(steep[1], steep[2]));
  EXPECT_FALSE(validator_.corner_ok(steep[0], steep[1], steep[2]));
  EXPECT_TRUE(validator_.corner_ok(gentle[0], gentle[1], gentle[2]));
}

TEST_F(ValidatorTest, LegTooShortForItsFillets) {
  // Two 59 deg turns joined by a leg: each fillet needs 312.5 tan(29.5) = 177 m of it.
  VehicleLimits v = limits_;
  v.min_leg_length_m = 100;
  const TrajectoryValidator validator(map_, v);
  auto zigzag = [](double middle_m) {
    const double t = 59 * deg;
    const Vec3 a{1000, 1000, 200}, b{2000, 1000, 200};
    const Vec3 c = b + middle_m * Vec3(std::cos(t), std::sin(t), 0);
    const Vec3 d = c + Vec3(1000, 0, 0);
    return std::vector<Vec3>{a, b, c, d};
  };
  const auto report = validator.validate(zigzag(300), std::nullopt);
  expect_only(report, ViolationKind::TurnRadius);
  EXPECT_EQ(report.violations.front().segment, 1u);
  EXPECT_NEAR(report.violations.front().amount, 2 * 312.5 * std::tan(29.5 * deg) - 300, 1e-6);
  EXPECT_TRUE(validator.validate(zigzag(360), std::nullopt).feasible());
}

TEST_F(ValidatorTest, LegTooShortForItsPitchTransitions) {
  // Level, a climb at grade 0.5 over L metres, level: each pitch transition needs
  // 312.5 * 0.5 / 2 = 78.1 m of the climbing leg.
  VehicleLimits v = limits_;
  v.min_leg_length_m = 100;
  const TrajectoryValidator validator(map_, v);
  auto step = [](double climb_m) {
    return std::vector<Vec3>{{1000, 4500, 200},
                             {2000, 4500, 200},
                             {2000 + climb_m, 4500, 200 + 0.5 * climb_m},
                             {3000 + climb_m, 4500, 200 + 0.5 * climb_m}};
  };
  const auto report = validator.validate(step(150), std::nullopt);
  expect_only(report, ViolationKind::PitchRadius);
  EXPECT_NEAR(report.violations.front().amount, 312.5 * 0.5 - 150, 1e-6);
  EXPECT_TRUE(validator.validate(step(170), std::nullopt).feasible());
}

TEST_F(ValidatorTest, CircularZoneFromTheGround) {
  // Ending 10 m inside the eastern edge (a plan keeps the 5 m tracking tolerance from it).
  const auto through = check({{6000, 5200, 300}, {9990, 5200, 300}});
  expect_only(through, ViolationKind::NoFlyZone);
  // Inside the circle grown by the 25 m margin: 2 x 525 m along its diameter.
  EXPECT_NEAR(through.violations.front().amount, 1050.0, 1e-3);
  // Above the zone's ceiling (400 m) plus the tolerance the same ground track is allowed.
  EXPECT_TRUE(check({{6000, 5200, 406}, {9990, 5200, 406}}).feasible());
  // Beside it: 30 m off the circle passes, 20 m off (inside the margin) does not.
  EXPECT_TRUE(check({{6000, 5730, 300}, {9990, 5730, 300}}).feasible());
  expect_only(check({{6000, 5720, 300}, {9990, 5720, 300}}), ViolationKind::NoFlyZone);
}

TEST_F(ValidatorTest, PolygonZoneWithAFloor) {
  // Under the floor (200 m) less the tolerance: allowed; in the band: a violation.
  EXPECT_TRUE(check({{6000, 3000, 190}, {9000, 3000, 190}}).feasible());
  const auto in_band = check({{6000, 3000, 300}, {9000, 3000, 300}});
  expect_only(in_band, ViolationKind::NoFlyZone);
  EXPECT_NEAR(in_band.violations.front().amount, 1000.0 + 2 * 25.0, 1e-3);
  expect_only(check({{6000, 3000, 197}, {9000, 3000, 197}}), ViolationKind::NoFlyZone);
  // A climb that crosses the floor inside the footprint is caught although both ends are
  // outside the band.
  expect_only(check({{7100, 2000, 150}, {7100, 3000, 450}}), ViolationKind::NoFlyZone);
  // Beside the polygon at 30 m passes, at 20 m does not.
  EXPECT_TRUE(check({{6970, 2000, 300}, {6970, 4000, 300}}).feasible());
  expect_only(check({{6980, 2000, 300}, {6980, 4000, 300}}), ViolationKind::NoFlyZone);
}

TEST_F(ValidatorTest, CeilingAboveDatum) {
  const auto report = check({{1000, 3000, 200}, {3000, 3000, 850}});
  expect_only(report, ViolationKind::Ceiling);
  EXPECT_NEAR(report.violations.front().amount, 850.0 - (800.0 - 5.0), 1e-9);
  EXPECT_TRUE(check({{1000, 3000, 200}, {3000, 3000, 795}}).feasible());
}

TEST(TrajectoryValidator, CeilingAboveGroundOnSlopedTerrain) {
  // A hill: a level leg across its flank has more and more air below it as the ground
  // falls away, so an above-ground ceiling breaks part-way along, not at either end.
  MapSpec spec;
  spec.bounds = {0, 6000, 0, 4000};
  spec.resolution_m = 100;
  spec.peaks = {{"hill", 3000, 2000, 500, 1000, 1000}};
  VehicleLimits v;
  v.ceiling = {Ceiling::Reference::AboveGround, 300};
  v.tracking_tolerance_m = 5;
  const EquivalentDigitalMap map(spec, v.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, v);
  const Vec3 a{3000, 2000, 780}, b{4500, 2000, 780};  // from the top down the east flank
  const auto report = validator.validate(std::vector<Vec3>{a, b}, std::nullopt);
  ASSERT_EQ(report.violations.size(), 1u);
  EXPECT_EQ(report.violations.front().kind, ViolationKind::Ceiling);
  // The amount is the largest height above the grid's low ground (at or below eq. 9,
  // from which an above-ground ceiling is measured) less the ceiling (295 m), measured here
  // by brute force on the map's own low-ground query; and that ground is not above the hill.
  double worst = 0.0, low_above_formula = -1e300;
  for (int k = 0; k <= 150000; ++k) {
    const Vec3 p = a + (double(k) / 150000.0) * (b - a);
    worst = std::max(worst, p.z() - map.low_ground_height_m(p.x(), p.y()));
    const double dx = (p.x() - 3000) / 1000, dy = (p.y() - 2000) / 1000;
    low_above_formula =
        std::max(low_above_formula, map.low_ground_height_m(p.x(), p.y()) - 500 * std::exp(-dx * dx - dy * dy));
  }
  EXPECT_NEAR(report.violations.front().amount, worst - 295.0, 1e-3);
  EXPECT_LE(low_above_formula, 1e-9);
  EXPECT_TRUE(validator.point_ok(a));
  EXPECT_FALSE(validator.point_ok(b));
  // Descending with the ground keeps under it: the twin passes.
  EXPECT_TRUE(validator.validate(std::vector<Vec3>{{3000, 2000, 700}, {4500, 2000, 320}}, std::nullopt).feasible());
}

TEST_F(ValidatorTest, OutOfBoundsNonFiniteAndTooFewPoints) {
  expect_only(check({{9000, 3000, 200}, {11000, 3000, 200}}), ViolationKind::OutOfBounds);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check({{1000, 3000, 200}, {nan, 3000, 200}}).count(ViolationKind::NonFinite), 1u);
  EXPECT_EQ(check({{1000, 3000, 200}}).count(ViolationKind::TooFewPoints), 1u);
  EXPECT_EQ(check({}).count(ViolationKind::TooFewPoints), 1u);
}

TEST_F(ValidatorTest, EachViolationIsReportedWhereTheLimitIsBroken) {
  // Issue 30 item 3 (C4 of the safety findings): an exit through the map's southern edge
  // is reported where the track crosses it, not at the middle of the piece (which lay
  // inside the map), with how far out it goes.
  const EquivalentDigitalMap bare(world(), limits_.min_lateral_clearance_m);
  const TrajectoryValidator flown(bare, limits_, {PathModel::Polyline});
  const auto out = flown.validate(std::vector<Vec3>{{1000, 1000, 400}, {1000, -0.5, 400}}, std::nullopt);
  expect_only(out, ViolationKind::OutOfBounds);
  EXPECT_NEAR(out.violations.front().where.y(), 0.0, 1e-3);
  EXPECT_NEAR(out.violations.front().where.x(), 1000.0, 1e-9);
  EXPECT_NEAR(out.violations.front().amount, 0.5, 1e-9);
  // Across the whole eastern edge: the first exit (x = 10000 less the plan's 5 m), not
  // the farthest point.
  const auto east = check({{9000, 1000, 400}, {9600, 1000, 400}, {10400, 1000, 400}});
  ASSERT_EQ(east.count(ViolationKind::OutOfBounds), 1u);
  for (const Violation& v : east.violations) {
    if (v.kind == ViolationKind::OutOfBounds) { EXPECT_NEAR(v.where.x(), 9995.0, 1e-3); }
  }
  // Through the circular zone: the report lies inside the circle grown by the margin.
  const auto zone = check({{6000, 5200, 300}, {9990, 5200, 300}});
  expect_only(zone, ViolationKind::NoFlyZone);
  EXPECT_LE((horizontal(zone.violations.front().where) - Vec2(8000, 5200)).norm(), 525.0 + 1e-6);
  // Above the ceiling on a climb: at its top.
  const auto high = check({{1000, 3000, 200}, {3000, 3000, 850}});
  expect_only(high, ViolationKind::Ceiling);
  EXPECT_NEAR(high.violations.front().where.z(), 850.0, 1.0);
}

TEST_F(ValidatorTest, APlanKeepsTheTrackingToleranceFromTheMapEdgeAFlownTrackNeedNot) {
  // 3 m inside the northern edge (y = 6000): the vehicle, flying within the 5 m tracking
  // tolerance of this plan, could leave the map by 2 m, so the plan is out of bounds by
  // that much; a flown track there is inside.
  const std::vector<Vec3> along_edge{{1000, 5997, 200}, {3000, 5997, 200}};
  const auto plan = check(along_edge);
  expect_only(plan, ViolationKind::OutOfBounds);
  EXPECT_NEAR(plan.violations.front().amount, 5.0 - 3.0, 1e-9);
  EXPECT_FALSE(validator_.point_ok(along_edge.front()));
  EXPECT_TRUE(validator_.point_ok({1000, 5994, 200}));

  const EquivalentDigitalMap bare =
      map_.with_lateral_margin(TrajectoryValidator::required_lateral_margin_m(limits_, PathModel::Polyline));
  const TrajectoryValidator flown(bare, limits_, ValidatorOptions{PathModel::Polyline});
  EXPECT_TRUE(flown.validate(along_edge, std::nullopt).feasible());
  EXPECT_EQ(flown.validate(std::vector<Vec3>{{1000, 6001, 200}, {3000, 6001, 200}}, std::nullopt)
                .count(ViolationKind::OutOfBounds),
            1u);
}

TEST_F(ValidatorTest, EveryViolationIsReported) {
  // One trajectory breaking five constraints at once: the report lists each.
  const std::vector<Vec3> pts{{3000, 1000, 200}, {3100, 1000, 200}, {7000, 1000, 200}, {7000, 4000, 900}};
  const auto report = check(pts, 3000.0);
  EXPECT_EQ(report.count(ViolationKind::MinLegLength), 1u);
  EXPECT_EQ(report.count(ViolationKind::Clearance), 1u);
  EXPECT_EQ(report.count(ViolationKind::Turn), 1u);
  EXPECT_EQ(report.count(ViolationKind::Ceiling), 1u);
  EXPECT_EQ(report.count(ViolationKind::MaxRange), 1u);
}

TEST_F(ValidatorTest, AScreenGivesTheVerdictOfTheFullJudgement) {
  // Random four-point paths over the wall, the zones and under the ceiling: screen() must
  // accept exactly what validate() accepts, with the same report when it does, and reject
  // with at least one violation (it stops at the first and leaves a lateral intrusion
  // unmeasured). Feasible paths, lateral-only rejections and others are all drawn.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(200.0, 9800.0), y(200.0, 5800.0), z(150.0, 820.0);
  int feasible = 0, lateral_only = 0, too_long_only = 0, rejected = 0;
  for (int n = 0; n < 1500; ++n) {
    std::vector<Vec3> pts{{x(rng), y(rng), z(rng)}};
    for (int k = 0; k < 3; ++k) {
      // Short hops from the last point, so that many paths turn and climb within limits.
      const Vec3& last = pts.back();
      const double heading = 2.0 * std::numbers::pi * std::uniform_real_distribution<double>(0, 1)(rng);
      const double step = std::uniform_real_distribution<double>(400.0, 2500.0)(rng);
      pts.push_back({std::clamp(last.x() + step * std::cos(heading), 100.0, 9900.0),
                     std::clamp(last.y() + step * std::sin(heading), 100.0, 5900.0),
                     std::clamp(last.z() + std::uniform_real_distribution<double>(-300.0, 300.0)(rng), 100.0, 850.0)});
    }
    if (n % 10 == 0) {  // along the wall's west face, some inside the margin only sideways
      const double face = std::uniform_real_distribution<double>(4950.0, 4990.0)(rng);
      const double level = std::uniform_real_distribution<double>(150.0, 290.0)(rng);
      pts = {{face, 2500, level}, {face, 100, level}};
    }
    const double range = n % 3 == 0 ? 4000.0 : 9000.0;  // some too long, nothing else wrong
    const ValidationReport full = validator_.validate(pts, range);
    const ValidationReport screened = validator_.screen(pts, range);
    ASSERT_EQ(screened.feasible(), full.feasible()) << "path " << n;
    if (full.feasible()) {
      ++feasible;
      EXPECT_EQ(screened.length_m, full.length_m);
      EXPECT_EQ(screened.min_clearance_m, full.min_clearance_m);
      EXPECT_EQ(screened.max_range_m, full.max_range_m);
    } else {
      ++rejected;
      EXPECT_FALSE(screened.violations.empty());
      lateral_only += full.violations.size() == full.count(ViolationKind::LateralClearance);
      too_long_only += full.violations.size() == full.count(ViolationKind::MaxRange);
    }
  }
  EXPECT_GT(feasible, 30);
  EXPECT_GT(rejected, 300);
  EXPECT_GT(lateral_only, 0);
  EXPECT_GT(too_long_only, 0);
}

TEST_F(ValidatorTest, RemainingSafetyIsCheckedFromAPointOn) {
  // The wall is crossed 2 km into the path: from 2.5 km on, the rest is safe.
  const FlyablePath path = validator_.path_of(std::vector<Vec3>{{3000, 1000, 200}, {9000, 1000, 200}});
  EXPECT_EQ(validator_.check_safety(path, 0.0).count(ViolationKind::Clearance), 1u);
  EXPECT_TRUE(validator_.check_safety(path, 2500.0).feasible());
}

// A map source that has lost its data: every height is NaN.
class NanSource final : public TerrainSource {
 public:
  double height_m(double, double) const override { return std::nan(""); }
};

MapSpec nan_spec() {
  MapSpec spec;
  spec.bounds = {0, 1000, 0, 1000};
  spec.resolution_m = 100;
  return spec;
}

TEST(TrajectoryValidator, AbsurdCoordinatesAreReportedNotWalkedForever) {
  const VehicleLimits limits;
  const EquivalentDigitalMap map(nan_spec(), NanSource{}, limits.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, limits);
  const auto report = validator.validate(std::vector<Vec3>{{100, 100, 500}, {1e300, 100, 500}}, std::nullopt);
  EXPECT_GE(report.count(ViolationKind::OutOfBounds), 1u);
}

TEST(TrajectoryValidator, RefusesAMapInflatedByTheWrongMargin) {
  const VehicleLimits limits;
  const EquivalentDigitalMap bare(nan_spec(), NanSource{}, 0.0);
  EXPECT_THROW(TrajectoryValidator(bare, limits), std::invalid_argument);
  VehicleLimits paper = limits;
  paper.min_lateral_clearance_m = 0.0;
  EXPECT_NO_THROW(TrajectoryValidator(bare, paper, ValidatorOptions{PathModel::Polyline}));
}

TEST(ValidationReport, OnlyTheValidatorMakesAReportFeasible) {
  const ValidationReport unfilled;
  EXPECT_TRUE(unfilled.violations.empty());
  EXPECT_FALSE(unfilled.feasible());
}

TEST(TrajectoryValidator, NanHeightsAreViolationsNotClearance) {
  const VehicleLimits limits;
  const EquivalentDigitalMap map(nan_spec(), NanSource{}, limits.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, limits);
  EXPECT_FALSE(validator.point_ok({100, 100, 500}));
  EXPECT_FALSE(validator.segment_ok({100, 100, 500}, {900, 100, 500}));
  const auto report = validator.validate(std::vector<Vec3>{{100, 100, 500}, {900, 100, 500}}, std::nullopt);
  EXPECT_EQ(report.count(ViolationKind::Clearance), 1u);
}

}  // namespace
}  // namespace uavplan
