#include "escape_manoeuvre.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/shape_intervals.hpp"

namespace uavplan::sim_detail {

namespace {

PathPiece arc_piece(const Vec2& centre, double radius, double start_angle, double sweep, double z0, double z1,
                    std::size_t leg) {
  PathPiece p;
  p.shape = PathPiece::Shape::Arc;
  p.centre = centre;
  p.radius_m = radius;
  p.start_angle_rad = start_angle;
  p.sweep_rad = sweep;
  p.z = {z0, z1 - z0, 0.0};
  p.horizontal_length_m = radius * std::abs(sweep);
  p.leg = leg;
  return p;
}

// Signed horizontal distance to a zone's edge: positive outside, negative inside.
double signed_zone_distance(const NoFlyZone& z, const Vec2& p) {
  if (z.shape == NoFlyZone::Shape::Circle) return (p - z.centre).norm() - z.radius_m;
  const double d = distance_to_ring(p, z.polygon);
  return z.contains_horizontal(p) ? -d : d;
}

}  // namespace

std::string EscapeManoeuvre::describe() const {
  std::string text = straight_m > 0.0 ? "straight " + std::to_string(std::lround(straight_m)) + " m, then a " : "a ";
  text +=
      std::string(hold.left ? "left" : "right") + " turn (radius " + std::to_string(std::lround(hold.radius_m)) + " m)";
  if (std::abs(climb_m) >= 0.5) {
    text += std::string(climb_m > 0.0 ? " climbing " : " descending ") +
            std::to_string(std::lround(std::abs(climb_m))) + " m";
  }
  return text + " to a level circle at " + std::to_string(std::lround(hold.altitude_m)) + " m";
}

std::vector<double> escape_altitudes(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p) {
  std::vector<double> out{p.z()};
  // Up: to the ceiling less a metre; without one, as high again as the clearance.
  // Below the ceiling by the tracking tolerance: the guidance overshoots a little where
  // the climb levels off.
  double top = p.z() + 4.0 * std::max(v.min_clearance_m, 50.0);
  const double below = std::max(v.tracking_tolerance_m, 1.0);
  if (v.ceiling.reference == Ceiling::Reference::AboveDatum) top = v.ceiling.value_m - below;
  if (v.ceiling.reference == Ceiling::Reference::AboveGround) {
    top = map.low_ground_height_m(p.x(), p.y()) + v.ceiling.value_m - below;
  }
  if (top > p.z() + 1.0) out.push_back(top);
  // Down: to h_min (and a metre) over the equivalent height below, as a first guess.
  const double low = map.obstacle_height_m(p.x(), p.y()) + v.min_clearance_m + 1.0;
  if (low < p.z() - 1.0) out.push_back(low);
  return out;
}

std::vector<EscapeManoeuvre> escape_set(const Vec3& position, double heading, const VehicleLimits& v, double radius,
                                        std::span<const double> altitudes, std::size_t leg, int straight_quarters) {
  std::vector<EscapeManoeuvre> out;
  if (!(radius > 0.0)) return out;
  const double lap_m = 2.0 * std::numbers::pi * radius;
  const Vec3 dir(std::cos(heading), std::sin(heading), 0.0);
  // An escape may use the whole climb limit: it is flown from the vehicle's own state, and
  // judged as flown (flown_excess_m), transients and all.
  const double grade = std::tan(std::clamp(v.max_climb_rad, 0.0, 1.4));
  for (const double z : altitudes) {
    const double climb = z - position.z();
    if (std::abs(climb) > 0.5 && !(grade > 0.0)) continue;
    // Straight on in eighths of a lap: a turn begun a little later can clear a corner
    // that one begun at once, or a quarter lap later, cannot.
    for (int q = 0; q <= 2 * straight_quarters; ++q) {
      const double straight = q * lap_m / 8.0;
      const Vec3 entry = position + straight * dir;
      for (const bool left : {true, false}) {
        EscapeManoeuvre m;
        m.straight_m = straight;
        m.climb_m = climb;
        if (q > 0) m.lead.push_back(PathPiece::line(position, entry, leg));
        HoldPattern circle = HoldPattern::at(entry, heading, radius, left);
        const double turn = left ? 1.0 : -1.0;
        // The climbing (or descending) turn, in pieces of at most half a lap.
        double angle = circle.entry_angle_rad;
        double sweep_left = std::abs(climb) > 0.5 ? std::abs(climb) / grade / radius : 0.0;
        double z_at = position.z();
        while (sweep_left > 1e-9) {
          const double sweep = std::min(sweep_left, std::numbers::pi);
          const double z_next = z_at + climb * sweep / (std::abs(climb) / grade / radius);
          m.lead.push_back(arc_piece(circle.centre, radius, angle, turn * sweep, z_at, z_next, leg));
          angle += turn * sweep;
          z_at = z_next;
          sweep_left -= sweep;
        }
        circle.altitude_m = z;
        circle.entry_angle_rad = angle;
        m.hold = circle;
        out.push_back(std::move(m));
      }
    }
  }
  return out;
}

std::vector<EscapeManoeuvre> way_out_set(const Vec3& position, double heading, const VehicleLimits& v, double radius,
                                         std::span<const double> altitudes, std::size_t leg) {
  std::vector<EscapeManoeuvre> out;
  if (!(radius > 0.0)) return out;
  const double lap_m = 2.0 * std::numbers::pi * radius;
  const double grade = std::tan(std::clamp(v.max_climb_rad, 0.0, 1.4));
  for (const double z : altitudes) {
    const double climb = z - position.z();
    // 0: straight on at once (climbing or descending on it); else a full-rate turn.
    for (int turn_deg = 0; turn_deg < 360; turn_deg += 30) {
      // Out of a zone or a threat as wide as many laps: straights of a quarter lap to 8
      // laps (pruned early when worse).
      for (const double laps : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
        const double straight = laps * lap_m;
        const double arc_m = radius * turn_deg * std::numbers::pi / 180.0;
        if (std::abs(climb) > grade * (arc_m + straight)) continue;  // cannot get there on this way
        for (const bool left : {true, false}) {
          if (turn_deg == 0 && !left) continue;  // straight on has no side
          EscapeManoeuvre m;
          const double sign = left ? 1.0 : -1.0;
          const double sweep = sign * turn_deg * std::numbers::pi / 180.0;
          // The climb (or descent) begins at once, on the turn: out of a threat's field
          // both the turn away and the climb gain from the first second.
          const double on_arc = std::clamp(climb, -grade * arc_m, grade * arc_m);
          Vec3 turned = position;
          if (turn_deg > 0) {
            const HoldPattern first = HoldPattern::at(position, heading, radius, left);
            m.lead.push_back(arc_piece(first.centre, radius, first.entry_angle_rad, sweep, position.z(),
                                       position.z() + on_arc, leg));
            turned = m.lead.back().at(1.0);
          }
          const double out_heading = heading + sweep;
          const Vec3 end = turned + straight * Vec3(std::cos(out_heading), std::sin(out_heading), 0.0) +
                           Vec3(0.0, 0.0, climb - on_arc);
          m.lead.push_back(PathPiece::line(turned, end, leg));
          m.hold = HoldPattern::at(end, out_heading, radius, left);
          m.straight_m = straight;
          m.climb_m = climb;
          out.push_back(std::move(m));
        }
      }
    }
  }
  return out;
}

double collision_depth_m(const EquivalentDigitalMap& map, const Vec3& p) {
  if (!map.bounds().contains(p.x(), p.y())) return 0.0;
  double top = map.ground_height_m(p.x(), p.y());
  if (const auto roof = map.building_height_m(p.x(), p.y())) top = std::max(top, *roof);
  return std::max(0.0, top - p.z());
}

double zone_excess_m(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const NoFlyZone& z : map.no_fly_zones()) {
    if (p.z() < z.floor_m || p.z() > z.ceiling_m) continue;
    worst = std::max(worst, v.min_lateral_clearance_m - signed_zone_distance(z, horizontal(p)));
  }
  return worst;
}

double bare_limit_excess_m(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p) {
  const MapBounds& b = map.bounds();
  double worst = std::max({b.x_min_m - p.x(), p.x() - b.x_max_m, b.y_min_m - p.y(), p.y() - b.y_max_m});
  if (worst > 0.0) return worst;  // off the map nothing else is known
  const double r = v.min_lateral_clearance_m;
  const double below = v.min_clearance_m - (p.z() - map.obstacle_height_m(p.x(), p.y()));
  worst = std::max(worst, below);
  // The lateral term is at most r, and nothing stands above the band within the map's
  // own margin where its floor clears: the costly distance search only where it decides.
  const bool floor_clear = map.lateral_margin_m() >= r && map.floor_clears(p.x(), p.y(), p.z(), v.min_clearance_m);
  if (r > 0.0 && below < r && !floor_clear) {
    worst = std::max(worst, r - map.obstacle_distance_m(p, p.z() - v.min_clearance_m, r));
  }
  worst = std::max(worst, zone_excess_m(map, v, p));
  if (v.ceiling.reference == Ceiling::Reference::AboveDatum) worst = std::max(worst, p.z() - v.ceiling.value_m);
  if (v.ceiling.reference == Ceiling::Reference::AboveGround) {
    worst = std::max(worst, p.z() - map.low_ground_height_m(p.x(), p.y()) - v.ceiling.value_m);
  }
  return worst;
}

std::vector<PathPiece> pieces_to_judge(const EscapeManoeuvre& m, std::size_t leg) {
  std::vector<PathPiece> out = m.lead;
  const auto circle = m.hold.pieces(leg);
  out.insert(out.end(), circle.begin(), circle.end());
  return out;
}

Harm flown_harm(const EquivalentDigitalMap& map, const VehicleLimits& v, const EscapeFlight& flight,
                const VehicleState& state, std::span<const PathPiece> pieces, std::size_t settled_from,
                const Harm& to_beat) {
  FlyablePath path;
  path.pieces.assign(pieces.begin(), pieces.end());
  path.piece_start_m.assign(1, 0.0);
  double horizontal = 0.0;
  for (const PathPiece& p : pieces) {
    path.piece_start_m.push_back(path.piece_start_m.back() + p.length_m());
    horizontal += p.horizontal_length_m;
  }
  Harm harm;
  harm.worst_m = bare_limit_excess_m(map, v, state.position);
  // It cannot leave less than to_beat once it is worse at its worst, or as bad and
  // (as it may still end clear, or not) ending inside where to_beat ends clear, or as bad
  // and longer past a limit: the rest is not flown. Its worst and distance past only grow,
  // and it can only stop ending clear.
  const auto lost = [&] {
    if (harm.collision_m > to_beat.collision_m + Harm::worst_resolution_m) return true;
    if (harm.collision_m < to_beat.collision_m - Harm::worst_resolution_m) return false;
    if (harm.worst_m > to_beat.worst_m + Harm::worst_resolution_m) return true;
    if (harm.worst_m < to_beat.worst_m - Harm::worst_resolution_m) return false;
    if (to_beat.ends_clear && !harm.ends_clear) return true;
    if (!to_beat.ends_clear && harm.ends_clear) return false;
    return harm.past_m > to_beat.past_m;
  };
  if (path.pieces.empty() || lost()) return harm;
  const double dt = flight.time_step_s;
  // A few steps past the end: the guidance may lag the path's end by a little.
  const int steps = int(std::ceil(horizontal / std::max(v.speed_mps * dt, 1e-9))) + 2;
  VehicleState s = state;
  PathProgress progress;
  const std::span<const NoFlyZone> zones = map.no_fly_zones();
  // The distance past a limit, and flown inside a zone in one stretch, is the track between
  // a sample past it and the next one actually taken (a stride counted as such when the
  // next sample came sooner, at the end of a step, counted up to 3 times what was flown).
  double flown_m = 0.0;    // along the track to the start of this step
  double last_at_m = 0.0;  // along the track to the last sample
  bool last_past = harm.worst_m > 0.0;
  bool last_in_zone = !zones.empty() && zone_excess_m(map, v, state.position) > 0.0;
  double zone_run_m = 0.0;                  // flown inside a zone since the vehicle last was outside
  double next_m = escape_sample_spacing_m;  // the next sample, metres into the next step
  for (int k = 0; k < steps; ++k) {
    const TrackError where = flight.guidance.locate(path, s.position, progress);
    progress = where.at;
    if (where.past_end) break;
    const Vec3 from = s.position;
    flight.kinematics.step(s, flight.guidance.command(s, v.speed_mps, path, where), dt);
    const double len = (s.position - from).norm();
    // The excess changes by at most about a metre per metre flown (distances to walls,
    // zones and ground standing above the band), so a point clear by e metres needs no
    // other sample for e metres on: samples every metre only near a limit.
    const bool settled = progress.piece >= settled_from;
    for (double at = std::min(len, next_m); at <= len + 1e-9;) {
      const Vec3 q = from + (at / std::max(len, 1e-12)) * (s.position - from);
      const double e = bare_limit_excess_m(map, v, q);
      harm.worst_m = std::max(harm.worst_m, e);
      // Only below h_min can it be in the ground: look there alone.
      if (e > v.min_clearance_m - 1.0) harm.collision_m = std::max(harm.collision_m, collision_depth_m(map, q));
      if (settled && e > 0.0) harm.ends_clear = false;
      const double since_m = flown_m + at - last_at_m;
      last_at_m = flown_m + at;
      if (last_past) harm.past_m += since_m;
      last_past = e > 0.0;
      // A zone is judged by how far the track flies inside it (its margin) in one stretch,
      // as the flown verdict measures it; a circle settled inside is flown there for ever.
      if (!zones.empty()) {
        const bool in_zone = e > 0.0 && zone_excess_m(map, v, q) > 0.0;
        zone_run_m = in_zone ? zone_run_m + (last_in_zone ? since_m : 0.0) : 0.0;
        last_in_zone = in_zone;
        harm.worst_m = std::max(harm.worst_m, settled && in_zone ? settled_inside_zone_m : zone_run_m);
      }
      if (lost()) return harm;
      // Deep inside (or far clear) the sign holds for about |e| metres: half of it is a safe
      // stride inside, the worst then known to a quarter of its depth.
      at += std::clamp(std::abs(e) * (e > 0.0 ? 0.5 : 1.0), escape_sample_spacing_m, 25.0);
      next_m = at - len;
    }
    next_m = std::max(next_m, 0.0);
    flown_m += len;
  }
  return harm;
}

EscapeChoice least_harmful_escape(const EquivalentDigitalMap& map, const VehicleLimits& v, const EscapeFlight& flight,
                                  const VehicleState& state, std::span<const double> radii, std::size_t leg) {
  EscapeChoice best;
  const std::vector<double> altitudes = escape_altitudes(map, v, state.position);
  for (const bool ways_out : {false, true}) {
    for (const double r : radii) {
      std::vector<EscapeManoeuvre> set = ways_out ? way_out_set(state.position, state.yaw_rad, v, r, altitudes, leg)
                                                  : escape_set(state.position, state.yaw_rad, v, r, altitudes, leg);
      for (EscapeManoeuvre& m : set) {
        const Harm h = flown_harm(map, v, flight, state, pieces_to_judge(m, leg), m.lead.size(), best.harm);
        if (h < best.harm) {
          best = {true, std::move(m), h};
          // Clear of every limit: an escape, and the first in the order of preference.
          if (best.harm.clear()) return best;
        }
      }
    }
  }
  return best;
}

}  // namespace uavplan::sim_detail
