// A flown track against the vehicle's dynamics (issue 30 item 2): the safety findings'
// C1-C3 tracks and cases of our own, each broken alone, and a twin within the limit.
#include "uavplan/vehicle/flown_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace uavplan {
namespace {

VehicleLimits vehicle() {
  VehicleLimits v;
  v.speed_mps = 60.0;
  v.max_yaw_rate_radps = 0.2;
  v.max_pitch_rate_radps = 0.2;
  v.tracking_tolerance_m = 5.0;
  return v;
}

/// A level circle of the given radius flown at V, sampled every dt.
void circle(double radius, double dt, std::vector<Vec3>& p, std::vector<double>& t) {
  const double v = vehicle().speed_mps;
  for (int k = 0; k <= 200; ++k) {
    const double a = v * k * dt / radius;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a), 400.0);
    t.push_back(k * dt);
  }
}

std::size_t count(const std::vector<Violation>& vs, ViolationKind kind) {
  std::size_t n = 0;
  for (const Violation& v : vs) n += v.kind == kind;
  return n;
}

TEST(FlownDynamics, AnInstantCornerBetweenSparseSamplesIsATurnRateViolation) {
  // C1: 1 km chords at 60 m/s with a 90 degree corner: the rate over the chords is within
  // the limit, the corner is not flyable.
  const std::vector<Vec3> p{{1000, 1000, 400}, {2000, 1000, 400}, {2000, 2000, 400}};
  const std::vector<double> t{0.0, 1000.0 / 60.0, 2000.0 / 60.0};
  const auto v = check_flown_dynamics(p, t, vehicle());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::TurnRate);
  EXPECT_EQ(v[0].segment, 1u);
  EXPECT_NEAR(v[0].where.x(), 2000.0, 1e-9);
  // The rate needed to pass within the 5 m tracking tolerance: V / (5 / (sqrt 2 - 1)).
  EXPECT_NEAR(v[0].amount, 60.0 * (std::sqrt(2.0) - 1.0) / 5.0 - 0.2, 1e-9);
}

TEST(FlownDynamics, ATurnAtTheLimitLoggedAtOneHertzPasses) {
  // A 1 Hz log of a turn at exactly the yaw-rate limit: its corners are cut by 1.25 m.
  std::vector<Vec3> p;
  std::vector<double> t;
  circle(60.0 / 0.2, 1.0, p, t);
  EXPECT_TRUE(check_flown_dynamics(p, t, vehicle()).empty());
}

TEST(FlownDynamics, SpeedAndTimeOrder) {
  // C2: 8 km in 1 s; C3: time running backwards.
  const std::vector<Vec3> fast{{1000, 1000, 400}, {9000, 1000, 400}};
  const auto a = check_flown_dynamics(fast, std::vector<double>{0.0, 1.0}, vehicle());
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].kind, ViolationKind::Speed);
  EXPECT_NEAR(a[0].amount, 8000.0 - 66.0, 1e-9);
  const std::vector<Vec3> back{{1000, 1000, 400}, {2000, 1000, 400}, {3000, 1000, 400}};
  const auto b = check_flown_dynamics(back, std::vector<double>{0.0, 20.0, 15.0}, vehicle());
  EXPECT_EQ(count(b, ViolationKind::TimeOrder), 1u);
  EXPECT_NEAR(b.front().amount, 5.0, 1e-9);
  // 5 % slow passes, 15 % slow does not.
  EXPECT_TRUE(check_flown_dynamics(fast, std::vector<double>{0.0, 8000.0 / 57.0}, vehicle()).empty());
  EXPECT_EQ(count(check_flown_dynamics(fast, std::vector<double>{0.0, 8000.0 / 51.0}, vehicle()), ViolationKind::Speed),
            1u);
}

TEST(FlownDynamics, ACircleAtTheRateLimitPassesAndATighterOneDoesNot) {
  std::vector<Vec3> p;
  std::vector<double> t;
  circle(60.0 / 0.2, 0.5, p, t);  // exactly the limit
  EXPECT_TRUE(check_flown_dynamics(p, t, vehicle()).empty());
  p.clear();
  t.clear();
  circle(60.0 / 0.25, 0.5, p, t);  // 25 % over it
  const auto v = check_flown_dynamics(p, t, vehicle());
  ASSERT_EQ(v.size(), 1u);  // one stretch, reported once
  EXPECT_EQ(v[0].kind, ViolationKind::TurnRate);
  EXPECT_NEAR(v[0].amount, 0.05, 1e-3);
}

TEST(FlownDynamics, APullUpFasterThanThePitchRateIsAViolation) {
  // Level, then 30 degrees up within one 0.5 s step: 1.05 rad/s against 0.2.
  std::vector<Vec3> p{{0, 0, 400}, {30, 0, 400}, {60, 0, 400}};
  const double h = 30.0 * std::cos(std::numbers::pi / 6), z = 30.0 * std::sin(std::numbers::pi / 6);
  p.emplace_back(60 + h, 0, 400 + z);
  p.emplace_back(60 + 2 * h, 0, 400 + 2 * z);
  const std::vector<double> t{0.0, 0.5, 1.0, 1.5, 2.0};
  const auto v = check_flown_dynamics(p, t, vehicle());
  ASSERT_EQ(count(v, ViolationKind::PitchRate), 1u);
  EXPECT_NEAR(v.front().amount, (std::numbers::pi / 6) / 0.5 - 0.2, 1e-9);
}

TEST(FlownDynamics, TrackingAgainstTheCertifiedPath) {
  // A straight path and a track 4 m then 9 m beside it: only the second stretch, once.
  FlyablePath path;
  path.pieces.push_back(PathPiece::line({0, 0, 400}, {3000, 0, 400}, 0));
  path.piece_start_m = {0.0, 3000.0};
  std::vector<Vec3> track;
  for (int x = 0; x <= 3000; x += 30) track.emplace_back(x, x < 1500 ? 4.0 : 9.0, 400.0);
  const auto v = check_tracking(track, path, vehicle());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::Tracking);
  EXPECT_NEAR(v[0].amount, 9.0 - 5.0, 0.26);
}

}  // namespace
}  // namespace uavplan
