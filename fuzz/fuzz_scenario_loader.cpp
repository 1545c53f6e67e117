// libFuzzer target: the YAML scenario loader (load_scenario_text), which also builds the
// map of every scenario it accepts and checks start and goal against it. The loader caps
// its input at 64 MiB itself; fuzz_input.hpp caps it at 1 MiB.
//
// The map is capped at 2^18 nodes (ScenarioLimits), not the library's 2 x 10^7: a valid
// 1.55 M-node map loads in 0.4 s in Release but took 16.5 s under this build's ASan, UBSan
// and coverage, past the fuzzer's 10 s limit, and building a large map exercises no
// reader code a small one does not. The refusal itself stays fuzzed, through the same
// branch as the library's bound; maps from 2^18 nodes to that bound are not built here.
//
// Relative file names (elevation rasters, airspace files) resolve against an empty
// directory, so that the fuzzer exercises the loader rather than GDAL on the shipped data.
//
// Oracles, for every accepted scenario: the bounds docs/scenario-format.md gives each
// value (map bounds finite, max > min, |v| <= 10^8; resolution and horizontal unit > 0;
// the vehicle's ranges; cost weights; start and goal finite and apart; peaks, threats,
// buildings, zones and events finite, zone radii and threat parameters > 0; zone floors
// and ceilings finite or the infinite defaults, floor < ceiling). Round trip: the
// scenario written back the way `uavplan run` writes DIR/scenario.yaml for an event
// (scenario_text_with_events, with the scenario's own events and seed) loads again to the
// same map (MapSpec ==, every layer bit for bit), vehicle, cost, start, goal, seed,
// origin, name, description and events.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "oracles.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/scenario_io/scenario_with_events.hpp"

namespace {

using uavplan::fuzz::finite_in;
constexpr double inf = std::numeric_limits<double>::infinity();

const std::filesystem::path& empty_base_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / "uavplan-fuzz-empty";
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    return d;
  }();
  return dir;
}

bool finite2(const uavplan::Vec2& v) { return v.allFinite(); }

void check_zone(const uavplan::NoFlyZone& z) {
  using uavplan::NoFlyZone;
  if (z.shape == NoFlyZone::Shape::Circle) {
    UAVPLAN_ORACLE("scenario: zone circle", finite2(z.centre) && finite_in(z.radius_m, 0.0, inf) && z.radius_m > 0.0);
  } else {
    UAVPLAN_ORACLE("scenario: zone polygon", z.polygon.size() >= 3);
    for (const auto& v : z.polygon) UAVPLAN_ORACLE("scenario: zone vertex", finite2(v));
  }
  UAVPLAN_ORACLE("scenario: zone band", !std::isnan(z.floor_m) && !std::isnan(z.ceiling_m) && z.floor_m != inf &&
                                            z.ceiling_m != -inf && z.floor_m < z.ceiling_m);
}

void check_threat(const uavplan::Threat& t) {
  UAVPLAN_ORACLE("scenario: threat", std::isfinite(t.x_m) && std::isfinite(t.y_m) && finite_in(t.alpha, 0.0, inf) &&
                                         t.alpha > 0.0 && finite_in(t.b, 0.0, inf) && t.b > 0.0 &&
                                         finite_in(t.c, 0.0, inf) && t.c > 0.0 && finite_in(t.d, 0.0, inf) &&
                                         t.d > 0.0 && finite_in(t.n, 0.0, inf) && t.n > 0.0);
}

/// docs/scenario-format.md's bounds.
void check_bounds(const uavplan::Scenario& s) {
  const auto& m = s.map;
  const auto& b = m.bounds;
  UAVPLAN_ORACLE("scenario: map bounds", finite_in(b.x_min_m, -1e8, 1e8) && finite_in(b.x_max_m, -1e8, 1e8) &&
                                             finite_in(b.y_min_m, -1e8, 1e8) && finite_in(b.y_max_m, -1e8, 1e8) &&
                                             b.x_max_m > b.x_min_m && b.y_max_m > b.y_min_m);
  UAVPLAN_ORACLE("scenario: resolution", std::isfinite(m.resolution_m) && m.resolution_m > 0.0 &&
                                             m.resolution_m <= std::min(b.width_m(), b.depth_m()));
  UAVPLAN_ORACLE("scenario: horizontal unit", std::isfinite(m.horizontal_unit_m) && m.horizontal_unit_m > 0.0);
  if (m.base_terrain) {
    const auto& t = *m.base_terrain;
    for (const double v : {t.a, t.b, t.c, t.d, t.e, t.f, t.g, t.scale_m, t.offset})
      UAVPLAN_ORACLE("scenario: base terrain finite", std::isfinite(v));
  }
  for (const auto& p : m.peaks)
    UAVPLAN_ORACLE("scenario: peak", std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.height_m) &&
                                         std::isfinite(p.x_decay_m) && p.x_decay_m > 0.0 &&
                                         std::isfinite(p.y_decay_m) && p.y_decay_m > 0.0);
  for (const auto& t : m.threats) check_threat(t);
  for (const auto& building : m.buildings) {
    UAVPLAN_ORACLE("scenario: building height", std::isfinite(building.height_m));
    for (const auto& v : building.footprint) UAVPLAN_ORACLE("scenario: building vertex", finite2(v));
  }
  for (const auto& z : m.no_fly_zones) check_zone(z);

  const auto& v = s.vehicle;
  const double pi = std::numbers::pi;
  UAVPLAN_ORACLE("scenario: speed", finite_in(v.speed_mps, 0.0, inf) && v.speed_mps > 0.0);
  UAVPLAN_ORACLE("scenario: min leg", finite_in(v.min_leg_length_m, 0.0, inf) && v.min_leg_length_m > 0.0);
  if (v.max_range_m) {
    UAVPLAN_ORACLE("scenario: max range", std::isfinite(*v.max_range_m) && *v.max_range_m > 0.0 &&
                                              *v.max_range_m >= (s.goal - s.start).norm());
  } else {
    UAVPLAN_ORACLE("scenario: max range factor", finite_in(v.max_range_factor, 1.0, inf));
  }
  UAVPLAN_ORACLE("scenario: min clearance", finite_in(v.min_clearance_m, 0.0, inf));
  UAVPLAN_ORACLE("scenario: max turn", finite_in(v.max_turn_rad, 0.0, pi + 1e-12) && v.max_turn_rad > 0.0);
  UAVPLAN_ORACLE("scenario: max climb", finite_in(v.max_climb_rad, 0.0, pi / 2 + 1e-12) && v.max_climb_rad > 0.0);
  UAVPLAN_ORACLE("scenario: sensor range", finite_in(v.sensor_range_m, 0.0, inf) && v.sensor_range_m > 0.0);
  UAVPLAN_ORACLE("scenario: yaw rate", finite_in(v.max_yaw_rate_radps, 0.0, inf) && v.max_yaw_rate_radps > 0.0);
  UAVPLAN_ORACLE("scenario: pitch rate", finite_in(v.max_pitch_rate_radps, 0.0, inf) && v.max_pitch_rate_radps > 0.0);
  UAVPLAN_ORACLE("scenario: lateral clearance", finite_in(v.min_lateral_clearance_m, 0.0, 1000.0));
  UAVPLAN_ORACLE("scenario: tracking tolerance", finite_in(v.tracking_tolerance_m, 0.0, 100.0));
  UAVPLAN_ORACLE("scenario: planning rate fraction",
                 finite_in(v.planning_rate_fraction, 0.0, 1.0) && v.planning_rate_fraction > 0.0);
  using Reference = uavplan::Ceiling::Reference;
  if (v.ceiling.reference != Reference::None) UAVPLAN_ORACLE("scenario: ceiling", std::isfinite(v.ceiling.value_m));
  if (v.ceiling.reference == Reference::AboveGround)
    UAVPLAN_ORACLE("scenario: ceiling above ground", v.ceiling.value_m > 0.0);
  UAVPLAN_ORACLE("scenario: w_length", finite_in(s.cost.length, 0.0, inf) && s.cost.length > 0.0);
  UAVPLAN_ORACLE("scenario: w_exposure", finite_in(s.cost.exposure, 0.0, inf));
  UAVPLAN_ORACLE("scenario: start and goal", s.start.allFinite() && s.goal.allFinite() && s.start != s.goal);
  if (s.origin)
    UAVPLAN_ORACLE("scenario: origin", finite_in(s.origin->latitude_deg, -90.0, 90.0) &&
                                           finite_in(s.origin->longitude_deg, -180.0, 180.0) &&
                                           std::isfinite(s.origin->altitude_m));
  for (const auto& e : s.events) {
    UAVPLAN_ORACLE("scenario: event time", finite_in(e.appear_time_s, 0.0, inf));
    UAVPLAN_ORACLE("scenario: event kind", e.threat.has_value() != e.no_fly_zone.has_value());
    if (e.threat) check_threat(*e.threat);
    if (e.no_fly_zone) check_zone(*e.no_fly_zone);
  }
}

bool same_vehicle(const uavplan::VehicleLimits& a, const uavplan::VehicleLimits& b) {
  using uavplan::fuzz::same_bits;
  return same_bits(a.speed_mps, b.speed_mps) && same_bits(a.min_leg_length_m, b.min_leg_length_m) &&
         a.max_range_m.has_value() == b.max_range_m.has_value() &&
         (!a.max_range_m || same_bits(*a.max_range_m, *b.max_range_m)) &&
         same_bits(a.max_range_factor, b.max_range_factor) && same_bits(a.min_clearance_m, b.min_clearance_m) &&
         same_bits(a.min_lateral_clearance_m, b.min_lateral_clearance_m) &&
         same_bits(a.tracking_tolerance_m, b.tracking_tolerance_m) &&
         same_bits(a.planning_rate_fraction, b.planning_rate_fraction) && same_bits(a.max_turn_rad, b.max_turn_rad) &&
         same_bits(a.max_climb_rad, b.max_climb_rad) && a.ceiling.reference == b.ceiling.reference &&
         same_bits(a.ceiling.value_m, b.ceiling.value_m) && same_bits(a.sensor_range_m, b.sensor_range_m) &&
         same_bits(a.max_yaw_rate_radps, b.max_yaw_rate_radps) &&
         same_bits(a.max_pitch_rate_radps, b.max_pitch_rate_radps);
}

bool same_events(const std::vector<uavplan::PopUpEvent>& a, const std::vector<uavplan::PopUpEvent>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || !uavplan::fuzz::same_bits(a[i].appear_time_s, b[i].appear_time_s) ||
        a[i].detection != b[i].detection || a[i].threat != b[i].threat || a[i].no_fly_zone != b[i].no_fly_zone)
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  const std::filesystem::path& base = empty_base_dir();
  static constexpr uavplan::ScenarioLimits limits{.max_grid_nodes = 262144.0};
  const auto s = accepted(data, size, [&base](std::string_view text) {
    return uavplan::load_scenario_text(text, "fuzz.yaml", base, limits);
  });
  if (!s) return 0;
  check_bounds(*s);

  const std::string text = uavplan::scenario_text_with_events(as_text(data, size), "fuzz.yaml", s->events, s->seed,
                                                              "written back by fuzz_scenario_loader");
  const auto back = reread("scenario round trip",
                           [&] { return uavplan::load_scenario_text(text, "fuzz-written.yaml", base, limits); });
  UAVPLAN_ORACLE("scenario round trip: name", back.name == s->name && back.description == s->description);
  // The elevation grid is compared by identity in MapSpec ==; the empty base directory
  // leaves none to load.
  UAVPLAN_ORACLE("scenario round trip: map", back.map == s->map);
  UAVPLAN_ORACLE("scenario round trip: vehicle", same_vehicle(back.vehicle, s->vehicle));
  UAVPLAN_ORACLE("scenario round trip: cost",
                 same_bits(back.cost.length, s->cost.length) && same_bits(back.cost.exposure, s->cost.exposure));
  UAVPLAN_ORACLE("scenario round trip: start and goal", back.start == s->start && back.goal == s->goal);
  UAVPLAN_ORACLE("scenario round trip: seed", back.seed == s->seed);
  UAVPLAN_ORACLE("scenario round trip: origin",
                 back.origin.has_value() == s->origin.has_value() &&
                     (!s->origin || (same_bits(back.origin->latitude_deg, s->origin->latitude_deg) &&
                                     same_bits(back.origin->longitude_deg, s->origin->longitude_deg) &&
                                     same_bits(back.origin->altitude_m, s->origin->altitude_m))));
  UAVPLAN_ORACLE("scenario round trip: events", same_events(back.events, s->events));
  return 0;
}
