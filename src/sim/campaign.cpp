#include "uavplan/sim/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <numbers>
#include <thread>

#include "uavplan/core/input_error.hpp"
#include "uavplan/local/differential_evolution.hpp"
#include "uavplan/local/local_replanner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/sim/plan_repair.hpp"

namespace uavplan {

namespace {

/// Position and horizontal left normal at 3D arc length s along a polyline.
void along(std::span<const Vec3> plan, double s, Vec3& point, Vec2& normal) {
  const std::vector<double> cum = cumulative_length_m(plan);
  std::size_t k = 1;
  while (k + 1 < plan.size() && cum[k] < s) ++k;
  const double len = cum[k] - cum[k - 1];
  const double t = len > 0.0 ? std::clamp((s - cum[k - 1]) / len, 0.0, 1.0) : 0.0;
  point = plan[k - 1] + t * (plan[k] - plan[k - 1]);
  Vec2 d = horizontal(plan[k]) - horizontal(plan[k - 1]);
  d = d.norm() > 1e-9 ? Vec2(d.normalized()) : Vec2::UnitX();
  normal = Vec2(-d.y(), d.x());
}

std::string describe_first(const ValidationReport& verdict) {
  if (verdict.violations.empty()) return {};
  const Violation& v = verdict.violations.front();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s at (%.0f, %.0f, %.0f) by %.3g", std::string(to_string(v.kind)).c_str(),
                v.where.x(), v.where.y(), v.where.z(), v.amount);
  return buf;
}

CampaignFlight summarise(std::size_t index, const std::string& local, const PopUpEvent& event,
                         const SimulationResult& f) {
  CampaignFlight out;
  out.event_index = index;
  out.local_replanner = local;
  out.event = event;
  out.outcome = classify_flight(f);
  out.status = f.status;
  out.reason = f.reason;
  if (!f.contingencies.empty()) out.contingency = std::string(to_string(f.contingencies.back().action));
  out.decision_max_s = f.slowest_decision_s();
  out.replan_decision_max_s = f.slowest_replan_decision_s();
  out.hold_retry_decision_max_s = f.slowest_hold_retry_s();
  out.replan_decision_cpu_max_s = f.slowest_replan_decision_cpu_s();
  out.replans = f.replans.size();
  for (const ReplanRecord& r : f.replans) {
    out.affected = true;
    out.latency_max_s = std::max(out.latency_max_s, r.latency_s);
    if (r.late) ++out.late_decisions;
    for (const ReplanAttempt& a : r.attempts) {
      if (!a.global) out.local_attempt_max_s = std::max(out.local_attempt_max_s, a.latency_s);
    }
    if (r.accepted) {
      ++out.accepted_replans;
      out.detour_cost += r.detour_cost.total;
    }
  }
  if (!f.detections.empty()) {
    out.detection_distance_m = f.detections.front().distance_m;
    out.no_reaction_distance = f.detections.front().no_reaction_distance;
  }
  out.flown_violations = f.flown_verdict.violations.size();
  out.first_violation = describe_first(f.flown_verdict);
  out.flown_cost = f.flown_cost.total;
  out.max_cross_track_m = f.max_cross_track_m;
  return out;
}

}  // namespace

std::string_view to_string(CampaignMix mix) noexcept {
  switch (mix) {
    case CampaignMix::Single: return "single";
    case CampaignMix::DuringHold: return "hold";
    case CampaignMix::OnWayBack: return "way-back";
    case CampaignMix::WideSensed: return "wide";
  }
  return "unknown";
}

std::optional<CampaignMix> campaign_mix_named(std::string_view name) noexcept {
  for (const CampaignMix m :
       {CampaignMix::Single, CampaignMix::DuringHold, CampaignMix::OnWayBack, CampaignMix::WideSensed}) {
    if (to_string(m) == name) return m;
  }
  return std::nullopt;
}

namespace {

PopUpEvent zone_event(std::string name, double appear_s, PopUpEvent::Detection detection, NoFlyZone z) {
  PopUpEvent e;
  e.name = name;
  e.appear_time_s = appear_s;
  e.detection = detection;
  z.name = std::move(name);
  e.no_fly_zone = std::move(z);
  return e;
}

NoFlyZone circle(const Vec2& centre, double radius_m) {
  NoFlyZone z;
  z.shape = NoFlyZone::Shape::Circle;
  z.centre = centre;
  z.radius_m = radius_m;
  return z;
}

PopUpEvent threat_event(std::string name, double appear_s, const Vec2& centre, double alpha, double c, double d) {
  PopUpEvent e;
  e.name = name;
  e.appear_time_s = appear_s;
  e.detection = PopUpEvent::Detection::Sensor;
  Threat t;
  t.name = std::move(name);
  t.x_m = centre.x();
  t.y_m = centre.y();
  t.alpha = alpha;
  t.b = 1.0;
  t.c = c;
  t.d = d;
  t.n = 1.0;
  e.threat = t;
  return e;
}

// Inside the map by a margin (a fraction of its smaller side), so that a drawn centre is
// a valid event: the loader refuses a threat centre off the map.
Vec2 kept_inside(const Scenario& s, Vec2 p, double margin_fraction = 0.01) {
  const MapBounds& b = s.map.bounds;
  const double m = margin_fraction * std::min(b.width_m(), b.depth_m());
  return {std::clamp(p.x(), b.x_min_m + m, b.x_max_m - m), std::clamp(p.y(), b.y_min_m + m, b.y_max_m - m)};
}

}  // namespace

CampaignDraw draw_campaign(const Scenario& scenario, std::span<const Vec3> reference, std::size_t count,
                           std::uint64_t seed, CampaignEventKind kind, CampaignMix mix, const CampaignEventRanges& r) {
  CampaignDraw out;
  if (mix == CampaignMix::Single) {
    out.events = draw_campaign_events(scenario, reference, count, seed, kind, r);
    return out;
  }
  if (reference.size() < 2) return out;
  const VehicleLimits& v = scenario.vehicle;
  const double unit = scenario.map.horizontal_unit_m;
  const double length = polyline_length_m(reference);
  const double speed = std::max(v.speed_mps, 1e-9);
  const double radius = v.turn_radii().horizontal_m > 0.0 ? v.turn_radii().horizontal_m : unit;
  const double lead_s = r.hold_lead_s;
  const double lap_s = 2.0 * std::numbers::pi * radius / speed;
  // Each mix its own stream, so that a mix's draw does not depend on another's.
  DeRandom rng(seed * 0x9E3779B97F4A7C15ULL + 0x1D8E4E27C47D124FULL * (std::uint64_t(mix) + 1));
  for (std::size_t i = 0; i < count; ++i) {
    const std::string name = "campaign-" + std::to_string(i);
    std::vector<PopUpEvent> setup;
    Vec3 at;
    Vec2 normal;
    if (mix == CampaignMix::WideSensed) {
      const double s = length * rng.uniform(r.along_min, r.along_max);
      along(reference, s, at, normal);
      const Vec2 p = horizontal(at), tangent(normal.y(), -normal.x());
      const double appear = rng.uniform(r.appear_min, r.appear_max) * s / speed;
      const double side = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      const double range = std::max(v.sensor_range_m, unit);
      const int shape = int(rng.uniform(0.0, kind == CampaignEventKind::Threat ? 3.0 : 2.0));
      if (shape == 0) {  // a circle wider than the sensor range, the path inside its edge
        const double big = rng.uniform(1.0, 3.0) * range;
        const double inside = rng.uniform(0.1, 0.5) * unit;
        out.events.push_back(zone_event(name, appear, PopUpEvent::Detection::Sensor,
                                        circle(kept_inside(scenario, p + side * (big - inside) * normal), big)));
      } else if (shape == 1) {  // a thin polygon across the path, crossed off its middle
        const double half = 0.5 * rng.uniform(2.0, 6.0) * range;
        const double width = rng.uniform(0.2, 0.6) * unit;
        const Vec2 mid = p - side * rng.uniform(0.3, 0.5) * 2.0 * half * normal;
        NoFlyZone z;
        z.shape = NoFlyZone::Shape::Polygon;
        const Vec2 l = half * normal, w = 0.5 * width * tangent;
        z.polygon = {mid - l - w, mid + l - w, mid + l + w, mid - l + w};
        out.events.push_back(zone_event(name, appear, PopUpEvent::Detection::Sensor, z));
      } else {  // an elongated threat, its long axis along x or y, centred off the path
        const bool long_x = rng.uniform(0.0, 1.0) < 0.5;
        const double narrow = rng.uniform(2.0, 5.0), wide = rng.uniform(0.005, 0.05);
        const Vec2 off = (long_x ? Vec2(1.0, 0.0) : Vec2(0.0, 1.0)) * side * rng.uniform(1.0, 2.0) * range;
        out.events.push_back(threat_event(name, appear, kept_inside(scenario, p + off),
                                          rng.uniform(r.alpha_min, r.alpha_max), long_x ? wide : narrow,
                                          long_x ? narrow : wide));
      }
      out.setups.push_back({});
      continue;
    }
    // The goal closed at t_c: a broadcast zone round it, 1.5 formula units wide.
    const double t_c = rng.uniform(0.15, 0.6) * length / speed;
    setup.push_back(zone_event("goal-closed-" + std::to_string(i), t_c, PopUpEvent::Detection::Broadcast,
                               circle(horizontal(reference.back()), 1.5 * unit)));
    const double s_c = std::min(length, speed * t_c);
    if (mix == CampaignMix::DuringHold) {
      // Where it holds: about a lead ahead, a turn radius to either side.
      along(reference, std::min(length, s_c + lead_s * speed), at, normal);
      const Vec2 tangent(normal.y(), -normal.x());
      const Vec2 centre =
          horizontal(at) + rng.uniform(-3.0, 3.0) * radius * normal + rng.uniform(-2.0, 2.0) * radius * tangent;
      const double appear = t_c + rng.uniform(5.0, 5.0 + 2.0 * lap_s);
      if (kind == CampaignEventKind::NoFlyZone) {
        out.events.push_back(zone_event(name, appear, PopUpEvent::Detection::Broadcast,
                                        circle(kept_inside(scenario, centre), rng.uniform(0.5, 2.0) * radius)));
      } else {
        const double spread = rng.uniform(5.0, 30.0) * (unit / 1000.0) * (unit / 1000.0);
        out.events.push_back(threat_event(name, appear, kept_inside(scenario, centre),
                                          rng.uniform(r.alpha_min, r.alpha_max), spread, spread));
      }
    } else {  // OnWayBack: on the reference behind the vehicle, before it passes back there
      const double s_b = rng.uniform(0.15, 0.85) * s_c;
      along(reference, s_b, at, normal);
      const Vec2 centre = horizontal(at) + rng.uniform(-r.offset_units, r.offset_units) * unit * normal;
      const double appear = t_c + lap_s + rng.uniform(0.0, 1.0) * (s_c - s_b) / speed;
      if (kind == CampaignEventKind::NoFlyZone) {
        out.events.push_back(zone_event(
            name, appear, PopUpEvent::Detection::Broadcast,
            circle(kept_inside(scenario, centre), rng.uniform(r.radius_min_units, r.radius_max_units) * unit)));
      } else {
        const double spread = rng.uniform(r.spread_min, r.spread_max);
        out.events.push_back(threat_event(name, appear, kept_inside(scenario, centre),
                                          rng.uniform(r.alpha_min, r.alpha_max), spread, spread));
      }
    }
    out.setups.push_back(std::move(setup));
  }
  return out;
}

CampaignEventKind campaign_kind_of(const Scenario& scenario) noexcept {
  for (const PopUpEvent& e : scenario.events) {
    if (e.no_fly_zone) return CampaignEventKind::NoFlyZone;
  }
  return CampaignEventKind::Threat;
}

std::string_view to_string(CampaignOutcome outcome) noexcept {
  switch (outcome) {
    case CampaignOutcome::Safe: return "safe";
    case CampaignOutcome::Unavoidable: return "unavoidable";
    case CampaignOutcome::Unsafe: return "unsafe";
  }
  return "unknown";
}

CampaignOutcome classify_flight(const SimulationResult& flight) noexcept {
  if (flight.safe()) return CampaignOutcome::Safe;
  if (flight.had_unavoidable_event()) return CampaignOutcome::Unavoidable;
  return CampaignOutcome::Unsafe;
}

std::vector<PopUpEvent> draw_campaign_events(const Scenario& scenario, std::span<const Vec3> reference,
                                             std::size_t count, std::uint64_t seed, CampaignEventKind kind,
                                             const CampaignEventRanges& r) {
  std::vector<PopUpEvent> events;
  if (reference.size() < 2) return events;
  const double unit = scenario.map.horizontal_unit_m;
  const double length = polyline_length_m(reference);
  DeRandom rng(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = length * rng.uniform(r.along_min, r.along_max);
    Vec3 at;
    Vec2 normal;
    along(reference, s, at, normal);
    // A centre drawn past an edge is moved onto it, no margin: the others keep theirs.
    const Vec2 centre =
        kept_inside(scenario, horizontal(at) + rng.uniform(-r.offset_units, r.offset_units) * unit * normal, 0.0);
    PopUpEvent e;
    e.name = "campaign-" + std::to_string(i);
    e.appear_time_s = rng.uniform(r.appear_min, r.appear_max) * s / scenario.vehicle.speed_mps;
    if (kind == CampaignEventKind::Threat) {
      Threat t;
      t.name = e.name;
      t.x_m = centre.x();
      t.y_m = centre.y();
      t.alpha = rng.uniform(r.alpha_min, r.alpha_max);
      t.b = 1.0;
      t.c = t.d = rng.uniform(r.spread_min, r.spread_max);
      t.n = 1.0;
      e.detection = PopUpEvent::Detection::Sensor;
      e.threat = t;
    } else {
      NoFlyZone z;
      z.name = e.name;
      z.shape = NoFlyZone::Shape::Circle;
      z.centre = centre;
      z.radius_m = rng.uniform(r.radius_min_units, r.radius_max_units) * unit;
      e.detection = PopUpEvent::Detection::Broadcast;
      e.no_fly_zone = z;
    }
    events.push_back(std::move(e));
  }
  return events;
}

Scenario campaign_event_scenario(const Scenario& scenario, std::span<const PopUpEvent> events, std::size_t index,
                                 std::uint64_t campaign_seed, std::span<const std::vector<PopUpEvent>> setups) {
  if (index >= events.size()) throw std::out_of_range("campaign_event_scenario: no event " + std::to_string(index));
  Scenario one = scenario;
  one.events = index < setups.size() ? setups[index] : std::vector<PopUpEvent>{};
  one.events.push_back(events[index]);
  one.seed = campaign_seed + index;
  return one;
}

std::optional<std::string> only_events_problem(std::span<const std::size_t> only_events, std::size_t events) {
  for (std::size_t i = 0; i < only_events.size(); ++i) {
    const std::size_t e = only_events[i];
    if (e >= events) {
      return "event " + std::to_string(e) + " is not among the " + std::to_string(events) + " drawn (0 to " +
             std::to_string(events - 1) + ")";
    }
    if (std::find(only_events.begin(), only_events.begin() + std::ptrdiff_t(i), e) !=
        only_events.begin() + std::ptrdiff_t(i)) {
      return "event " + std::to_string(e) + " is named twice";
    }
  }
  return std::nullopt;
}

CampaignResult run_campaign(const Scenario& scenario, const CampaignOptions& options) {
  for (const std::string& name : options.local_replanners) (void)make_local_replanner(name);
  if (const auto why = only_events_problem(options.only_events, options.events)) {
    throw InputError("", "only_events", *why);
  }
  CampaignResult result;
  result.scenario = scenario.name;
  result.kind = campaign_kind_of(scenario);
  const auto shared_map = shared_planning_map(scenario);
  const EquivalentDigitalMap& map = *shared_map;
  result.reference = plan_reference(scenario, map, options.mission);
  if (!result.reference.feasible()) {
    throw InputError(scenario.source, "start/goal",
                     "the campaign needs a feasible reference, and " + options.mission.global_planner +
                         " found none: " + result.reference.reason);
  }
  result.mix = options.mix;
  CampaignEventRanges ranges = options.ranges;
  ranges.hold_lead_s = options.mission.simulation.replan_lead_time_s;
  CampaignDraw draw = draw_campaign(scenario, result.reference.trajectory.points, options.events, options.seed,
                                    result.kind, options.mix, ranges);
  result.events = std::move(draw.events);
  result.setups = std::move(draw.setups);
  const std::vector<PopUpEvent>& events = result.events;

  std::vector<std::size_t> flown = options.only_events;
  if (flown.empty()) {
    flown.resize(events.size());
    for (std::size_t e = 0; e < flown.size(); ++e) flown[e] = e;
  }
  // Every (event, method) flight is independent: a fixed slot per flight keeps the order
  // (and so the output) the same whatever the number of threads.
  const std::size_t methods = options.local_replanners.size();
  result.flights.resize(flown.size() * methods);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t job = next++; job < result.flights.size(); job = next++) {
      if (options.mission.stop.stop_requested()) break;  // the rest stays unflown
      const std::size_t e = flown[job / methods];
      const std::string& local = options.local_replanners[job % methods];
      const Scenario one = campaign_event_scenario(scenario, events, e, options.seed, result.setups);
      MissionConfig config = options.mission;
      config.local_replanner = local;
      config.seed = one.seed;
      const MissionRun run = fly_reference(one, map, config, result.reference);
      result.flights[job] = summarise(e, local, events[e], *run.flight);
      if (e < result.setups.size()) result.flights[job].setup = result.setups[e];
    }
  };
  const std::size_t threads = std::clamp<std::size_t>(options.jobs, 1, 64);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return result;
}

}  // namespace uavplan
