#include "uavplan/path/flyable_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace uavplan {
namespace {

constexpr double pi = std::numbers::pi;

/// G1 continuity: every piece starts where the previous one ends, heading the same way,
/// and the altitude and its grade are continuous (C1 in the vertical).
void expect_continuous(const FlyablePath& path) {
  for (std::size_t k = 1; k < path.pieces.size(); ++k) {
    const PathPiece& a = path.pieces[k - 1];
    const PathPiece& b = path.pieces[k];
    EXPECT_LT((a.at(1.0) - b.at(0.0)).norm(), 1e-6) << "gap before piece " << k;
    const double dh = std::remainder(a.heading_at(1.0) - b.heading_at(0.0), 2 * pi);
    EXPECT_LT(std::abs(dh), 1e-9) << "heading jump before piece " << k;
    EXPECT_NEAR(a.grade_at(1.0), b.grade_at(0.0), 1e-6) << "grade jump before piece " << k;
  }
}

TEST(FlyablePath, StraightLineIsOneLeg) {
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 200}};
  const FlyablePath p = make_flyable_path(w, {300, 300});
  ASSERT_EQ(p.pieces.size(), 1u);
  EXPECT_FALSE(p.pieces[0].is_arc());
  EXPECT_NEAR(p.length_m(), std::hypot(1000.0, 100.0), 1e-9);
}

TEST(FlyablePath, RightAngleTurnIsAQuarterCircleOfTheTurnRadius) {
  const double R = 200.0;
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 100}, {1000, 1000, 100}};
  const FlyablePath p = make_flyable_path(w, {R, 300});
  expect_continuous(p);
  EXPECT_NEAR(p.tangent_m[1], R, 1e-9);  // R tan(45 deg)
  double arc = 0.0;
  for (const PathPiece& piece : p.pieces) {
    if (!piece.is_arc()) continue;
    arc += piece.horizontal_length_m;
    EXPECT_NEAR(piece.radius_m, R, 1e-9);
    EXPECT_LT((piece.centre - Vec2(1000 - R, R)).norm(), 1e-9);
    EXPECT_GT(piece.curvature(), 0.0);  // a left turn
  }
  EXPECT_NEAR(arc, R * pi / 2, 1e-9);
  EXPECT_NEAR(p.length_m(), 2000.0 - 2 * R + R * pi / 2, 1e-6);
  // The fillet's middle is R (sqrt 2 - 1) inside the corner.
  const Vec3 mid = p.at_length(p.length_m() / 2);
  EXPECT_NEAR((horizontal(mid) - Vec2(1000, 0)).norm(), R * (std::sqrt(2.0) - 1), 1e-6);
  EXPECT_EQ(p.turn_shortfall_m[0] + p.turn_shortfall_m[1], 0.0);
}

TEST(FlyablePath, PitchTransitionIsAParabolaAtTheVerticalRadius) {
  const double Rv = 400.0;
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 100}, {2000, 0, 400}};  // level, then grade 0.3
  const FlyablePath p = make_flyable_path(w, {200, Rv});
  expect_continuous(p);
  EXPECT_NEAR(p.transition_m[1], 0.5 * Rv * 0.3, 1e-9);
  // Its curvature z'' is 1 / Rv; into a climb it is convex, so it stays on or above the
  // polyline (which is the upper envelope of its two lines there).
  for (const PathPiece& piece : p.pieces) {
    if (piece.z.c2 == 0.0) continue;
    const double zpp = 2.0 * piece.z.c2 / (piece.horizontal_length_m * piece.horizontal_length_m);
    EXPECT_NEAR(zpp, 1.0 / Rv, 1e-9);
  }
  for (const Vec3& q : p.densify(5.0)) EXPECT_GE(q.z(), std::max(100.0, 100.0 + 0.3 * (q.x() - 1000.0)) - 1e-9);
  // Over a crest it is concave and cuts below: by Rv dg^2 / 8 at the waypoint.
  const std::vector<Vec3> crest{{0, 0, 100}, {1000, 0, 400}, {2000, 0, 100}};
  const FlyablePath c = make_flyable_path(crest, {200, Rv});
  const Vec3 top = c.at_length(c.length_m() / 2);
  EXPECT_NEAR(top.z(), 400.0 - Rv * 0.6 * 0.6 / 8.0, 0.05);
}

TEST(FlyablePath, LegTooShortForItsFilletsIsShrunkAndRecorded) {
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 100}, {1000, 100, 100}, {2000, 100, 100}};
  const FlyablePath p = make_flyable_path(w, {200, 300});  // two 90 deg turns need 400 m
  EXPECT_NEAR(p.turn_shortfall_m[1], 300.0, 1e-9);
  EXPECT_EQ(p.turn_shortfall_m[0], 0.0);
  expect_continuous(p);
}

TEST(FlyablePath, DensifyStaysOnThePathWithinTheStep) {
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 100}, {1500, 800, 300}, {2500, 900, 300}};
  const FlyablePath p = make_flyable_path(w, {250, 300});
  const std::vector<Vec3> d = p.densify(20.0);
  EXPECT_LT((d.front() - w.front()).norm(), 1e-9);
  EXPECT_LT((d.back() - w.back()).norm(), 1e-9);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LE((d[i] - d[i - 1]).norm(), 20.0 + 1e-9);
}

TEST(FlyablePath, PolylinePathIsTheLegsThemselves) {
  const std::vector<Vec3> w{{0, 0, 100}, {1000, 0, 100}, {1000, 1000, 100}};
  const FlyablePath p = make_polyline_path(w);
  ASSERT_EQ(p.pieces.size(), 2u);
  EXPECT_NEAR(p.length_m(), 2000.0, 1e-9);
}

TEST(PathPiece, SubPieceIsTheSameCurve) {
  PathPiece arc;
  arc.shape = PathPiece::Shape::Arc;
  arc.centre = {10, 20};
  arc.radius_m = 50;
  arc.start_angle_rad = 0.3;
  arc.sweep_rad = -1.2;
  arc.horizontal_length_m = 60;
  arc.z = {100, 20, -5};
  const PathPiece sub = arc.sub_piece(0.25, 0.75);
  for (double w : {0.0, 0.3, 1.0}) EXPECT_LT((sub.at(w) - arc.at(0.25 + 0.5 * w)).norm(), 1e-9);
  EXPECT_NEAR(sub.horizontal_length_m, 30.0, 1e-12);
}

}  // namespace
}  // namespace uavplan
