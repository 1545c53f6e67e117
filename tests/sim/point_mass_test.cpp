#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "uavplan/sim/point_mass.hpp"
#include "uavplan/sim/plan_repair.hpp"

namespace uavplan {
namespace {

TEST(PointMassKinematics, RespectsRateAndClimbLimitsAndKeepsSpeed) {
  VehicleLimits limits;
  limits.speed_mps = 40.0;
  limits.max_yaw_rate_radps = 0.15;
  limits.max_pitch_rate_radps = 0.1;
  limits.max_climb_rad = 0.4;
  const PointMassKinematics kin(limits);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wild(-3.0, 3.0);
  VehicleState s;
  const double dt = 0.5;
  for (int i = 0; i < 2000; ++i) {
    const VehicleState before = s;
    const AppliedRates applied = kin.step(s, {wild(rng), wild(rng)}, dt);
    EXPECT_LE(std::abs(applied.yaw_rate_radps), limits.max_yaw_rate_radps + 1e-12);
    EXPECT_LE(std::abs(applied.pitch_rate_radps), limits.max_pitch_rate_radps + 1e-12);
    EXPECT_LE(std::abs(wrap_angle_rad(s.yaw_rad - before.yaw_rad)), limits.max_yaw_rate_radps * dt + 1e-12);
    EXPECT_LE(std::abs(s.pitch_rad - before.pitch_rad), limits.max_pitch_rate_radps * dt + 1e-12);
    EXPECT_LE(std::abs(s.pitch_rad), limits.max_climb_rad + 1e-12);
    // Speed is constant: the chord of one step is at most V dt and nearly equal to it.
    const double moved = (s.position - before.position).norm();
    EXPECT_LE(moved, limits.speed_mps * dt + 1e-9);
    EXPECT_GT(moved, 0.99 * limits.speed_mps * dt);
    EXPECT_NEAR(s.time_s, before.time_s + dt, 1e-12);
  }
}

TEST(PointMassKinematics, ZeroRatesFlyStraightAlongEquationTwo) {
  VehicleLimits limits;
  limits.speed_mps = 50.0;
  const PointMassKinematics kin(limits);
  VehicleState s;
  s.yaw_rad = std::numbers::pi / 6.0;
  s.pitch_rad = 0.1;
  for (int i = 0; i < 10; ++i) kin.step(s, {}, 1.0);
  const double d = 500.0;
  EXPECT_NEAR(s.position.x(), d * std::cos(0.1) * std::cos(std::numbers::pi / 6.0), 1e-9);
  EXPECT_NEAR(s.position.y(), d * std::cos(0.1) * std::sin(std::numbers::pi / 6.0), 1e-9);
  EXPECT_NEAR(s.position.z(), d * std::sin(0.1), 1e-9);
}

TEST(PointMassKinematics, FullRateTurnHasTheTurnRadius) {
  VehicleLimits limits;
  limits.speed_mps = 50.0;
  limits.max_yaw_rate_radps = 0.2;
  const PointMassKinematics kin(limits);
  EXPECT_DOUBLE_EQ(kin.turn_radius_m(), 250.0);
  VehicleState s;
  // Half a circle at full left yaw rate ends 2R to the left of the start.
  const double half_turn_s = std::numbers::pi / 0.2;
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) kin.step(s, {10.0, 0.0}, half_turn_s / steps);
  EXPECT_NEAR(s.position.x(), 0.0, 0.5);
  EXPECT_NEAR(s.position.y(), 500.0, 0.5);
}

TEST(PlanRepair, PointAlongPlanWalksAcrossWaypoints) {
  const std::vector<Vec3> plan{{0, 0, 0}, {1000, 0, 0}, {1000, 1000, 0}};
  const PlanPosition at = locate_on_leg(plan, {400, 30, 0}, 0);
  EXPECT_NEAR(at.s_m, 400.0, 1e-9);
  const Vec3 p = point_along_plan(plan, at, 900.0);
  EXPECT_NEAR(p.x(), 1000.0, 1e-9);
  EXPECT_NEAR(p.y(), 300.0, 1e-9);
  EXPECT_TRUE(point_along_plan(plan, at, 1e6).isApprox(plan.back()));
}

}  // namespace
}  // namespace uavplan
