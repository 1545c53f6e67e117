// The judge of a flown track fuses each event when it appears: the threats that appear
// before the first judged sample are fused before its one dilation, the others part by
// part. Checked here for every order of appearance against the track, with the expected
// verdict worked out from the threat's own height along the track.
#include "../../src/sim/flown_track_judge.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim_test_support.hpp"

namespace uavplan {
namespace {

constexpr double altitude_m = 300.0;

/// Straight along y = 0 at 300 m from x = 1 km to 39 km at the test vehicle's speed, a
/// sample every 100 m, each with its time.
Trajectory straight_track(double speed_mps) {
  Trajectory t;
  t.extra_columns = {"t"};
  for (double x = 1000.0; x <= 39000.0 + 1e-9; x += 100.0) {
    t.points.emplace_back(x, 0.0, altitude_m);
    t.extra_values.push_back((x - 1000.0) / speed_mps);
  }
  return t;
}

/// Whether a sample flown at or after `appear_s` is lower than the threat's height plus
/// the clearance: the arithmetic of eq. 10 alone, no map.
bool track_meets_threat(const Trajectory& t, const Threat& threat, double appear_s, double clearance_m, double unit_m) {
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    if (t.extra(k, 0) < appear_s) continue;
    const Vec3& p = t.points[k];
    if (threat.height_m(p.x(), p.y(), unit_m) + clearance_m > p.z()) return true;
  }
  return false;
}

TEST(FlownTrackJudge, AnEventCountsFromItsAppearanceInEveryOrder) {
  const VehicleLimits vehicle = test::test_vehicle();
  const MapSpec spec = test::flat_spec();
  const EquivalentDigitalMap map(spec, vehicle.certified_lateral_margin_m());
  const Trajectory track = straight_track(vehicle.speed_mps);
  const double range_m = 1.5 * 38000.0;
  // The threat (2000 m tall at x = 20 km) tops the track's altitude less the clearance
  // from about x = 18.7 km to 21.3 km, which the vehicle flies between t = 354 and 406 s.
  // It appears before the track starts, at its first sample, before the vehicle gets
  // there, once it has passed, and after the track ends.
  for (const double appear_s : {-5.0, 0.0, 300.0, 500.0, 10000.0}) {
    SCOPED_TRACE("threat at " + std::to_string(appear_s) + " s");
    const std::vector<PopUpEvent> events{test::threat_event("pop-up", 20000, 0, appear_s)};
    const ValidationReport r = judge_flown_track(map, vehicle, events, track, range_m);
    const bool expected =
        track_meets_threat(track, *events[0].threat, appear_s, vehicle.min_clearance_m, spec.horizontal_unit_m);
    EXPECT_EQ(expected, appear_s <= 300.0);  // the cases are the ones described
    EXPECT_EQ(r.count(ViolationKind::Clearance) > 0, expected);
    EXPECT_EQ(r.feasible(), !expected);
  }
  // A no-fly zone across the track, known from the start or appearing behind the vehicle,
  // beside a threat that appears at once: the early zone is kept with the early threat.
  for (const double appear_s : {0.0, 500.0}) {
    SCOPED_TRACE("zone at " + std::to_string(appear_s) + " s");
    const std::vector<PopUpEvent> events{
        test::zone_event("zone", 10000, 0, 300, appear_s, PopUpEvent::Detection::Broadcast),
        test::threat_event("far", 30000, 9000, 0.0)};
    const ValidationReport r = judge_flown_track(map, vehicle, events, track, range_m);
    // The vehicle is at x = 10 km at t = 180 s.
    EXPECT_EQ(r.count(ViolationKind::NoFlyZone) > 0, appear_s < 180.0);
    EXPECT_EQ(r.count(ViolationKind::Clearance), 0u);  // the far threat stays 9 km off
  }
}

}  // namespace
}  // namespace uavplan
