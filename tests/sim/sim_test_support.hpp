#pragma once
// Hand-made scenes and a deterministic fake local replanner for the simulator tests.
#include <cmath>
#include <string_view>
#include <vector>

#include "../support/circle_zone.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/pop_up_event.hpp"

namespace uavplan::test {

/// Flat ground at 0 m, 40 km x 20 km (y in [-10, 10] km), 100 m grid, formula unit 1 km.
inline MapSpec flat_spec() {
  MapSpec spec;
  spec.bounds = {0.0, 40000.0, -10000.0, 10000.0};
  spec.resolution_m = 100.0;
  spec.horizontal_unit_m = 1000.0;
  return spec;
}

inline VehicleLimits test_vehicle() {
  VehicleLimits v;
  v.speed_mps = 50.0;
  v.min_leg_length_m = 1000.0;
  v.min_clearance_m = 40.0;
  v.sensor_range_m = 5000.0;
  v.max_yaw_rate_radps = 0.2;
  v.max_pitch_rate_radps = 0.2;
  v.max_range_factor = 1.5;
  return v;
}

/// Straight line along y = 0 at 300 m, waypoints every 2 km from x = 1 km to 39 km.
inline std::vector<Vec3> straight_reference() {
  std::vector<Vec3> ref;
  for (double x = 1000.0; x <= 39000.0 + 1e-9; x += 2000.0) ref.emplace_back(x, 0.0, 300.0);
  return ref;
}

/// A sharp threat (n = 2: short tails) whose field reaches ~1 km radius above 300 m.
inline PopUpEvent threat_event(std::string name, double x_m, double y_m, double appear_s = 0.0) {
  PopUpEvent e;
  e.name = name;
  e.appear_time_s = appear_s;
  e.detection = PopUpEvent::Detection::Sensor;
  Threat t;
  t.name = std::move(name);
  t.x_m = x_m;
  t.y_m = y_m;
  t.alpha = 2000.0;
  t.b = 1.0;
  t.c = 1.0;
  t.d = 1.0;
  t.n = 2.0;
  e.threat = t;
  return e;
}

inline PopUpEvent zone_event(std::string name, double x_m, double y_m, double radius_m, double appear_s,
                             PopUpEvent::Detection detection) {
  PopUpEvent e;
  e.name = name;
  e.appear_time_s = appear_s;
  e.detection = detection;
  e.no_fly_zone = test_support::circle_zone(std::move(name), x_m, y_m, radius_m);
  return e;
}

/// Goes around sideways: start, two points offset by W at 1/4 and 3/4 of the chord, goal;
/// tries growing W on both sides and returns the first the validator accepts.
class SidestepReplanner final : public LocalReplanner {
 public:
  std::string_view name() const override { return "sidestep"; }
  LocalResult replan(const LocalProblem& p) override {
    ++calls;
    seeds.push_back(p.seed);
    budgets.push_back(p.time_budget_s);
    LocalResult r;
    const Vec3 chord = p.local_goal - p.local_start;
    Vec2 n(-chord.y(), chord.x());
    if (n.norm() < 1e-9) {
      r.status = LocalStatus::InvalidProblem;
      r.reason = "degenerate chord";
      return r;
    }
    n.normalize();
    for (double w : {800.0, 1500.0, 2500.0, 3500.0, 5000.0}) {
      for (double side : {1.0, -1.0}) {
        const Vec3 off(side * w * n.x(), side * w * n.y(), 0.0);
        std::vector<Vec3> d{p.local_start, p.local_start + 0.25 * chord + off, p.local_start + 0.75 * chord + off,
                            p.local_goal};
        std::vector<Vec3> joined{p.approach_from};
        joined.insert(joined.end(), d.begin(), d.end());
        joined.push_back(p.depart_to);
        ++r.evaluations;
        ValidationReport v = p.validator.validate(joined, ValidationScope::detour());
        if (v.feasible() && polyline_length_m(d) <= p.max_length_m) {
          r.status = LocalStatus::Success;
          r.detour = d;
          r.verdict = v;
          r.cost = p.cost.evaluate(d);
          r.iterations = 1;
          r.stop_reason = "first feasible offset";
          return r;
        }
      }
    }
    r.status = LocalStatus::Infeasible;
    r.reason = "no sideways offset is feasible";
    return r;
  }
  int calls = 0;
  std::vector<std::uint64_t> seeds;
  std::vector<double> budgets;  ///< each call's time_budget_s
};

}  // namespace uavplan::test
