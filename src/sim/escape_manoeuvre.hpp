#pragma once
// The escape set (SPEC §4.1, §8.1): what the vehicle can still fly from its own state when
// no plan is certified. Private to src/sim: the contingency flies one (a hold entered at
// once, an emergency hold, or the least harmful when none is clear), and the label
// "unavoidable" is given only when none keeps clear.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "hold_pattern.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/path/path_piece.hpp"
#include "uavplan/sim/path_guidance.hpp"
#include "uavplan/sim/point_mass.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan::sim_detail {

/// Straight on from the vehicle for straight_m, then a turn on the hold's circle that
/// climbs or descends (a helix at a grade within the climb limit) to the hold's altitude,
/// then the level circle itself, flown until something better is found.
struct EscapeManoeuvre {
  std::vector<PathPiece> lead;  ///< the straight (if any) and the climbing or descending turn
  HoldPattern hold;             ///< the level circle, entered where the lead ends
  double straight_m = 0.0;
  double climb_m = 0.0;  ///< the hold's altitude minus the start's

  /// "straight 120 m, then a left turn climbing 80 m" and the like.
  std::string describe() const;
};

/// The altitudes an escape may settle at from p: level first, then climbing to the
/// highest the ceiling allows (less the tracking tolerance), then descending as far as the clearance
/// over the ground below allows (an upper bound of where a descent helps; the excess
/// measure judges it).
std::vector<double> escape_altitudes(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p);

/// Every manoeuvre from (position, heading) at the given turn radius: for each altitude in
/// order, straight on for 0, 1/8, ..., 2 laps (straight_quarters quarters at most), then
/// left and right. Level ones first, so that where a level hold exists it is the one taken.
std::vector<EscapeManoeuvre> escape_set(const Vec3& position, double heading_rad, const VehicleLimits& v,
                                        double radius_m, std::span<const double> altitudes_m, std::size_t leg,
                                        int straight_quarters = 8);

/// Ways out: straight on, or a full-rate turn through 30, 60, ..., 330 degrees either way,
/// then straight on for a quarter lap to 8 laps, climbing or descending to each altitude
/// from the start of the turn at the climb limit, then the circle: the shortest way out of
/// a zone the vehicle is already in, out of a threat's field, or off a slope.
std::vector<EscapeManoeuvre> way_out_set(const Vec3& position, double heading_rad, const VehicleLimits& v,
                                         double radius_m, std::span<const double> altitudes_m, std::size_t leg);

/// How far p breaks the worst bare limit (h_min over the equivalent height, the lateral
/// margin to obstacles and zones in their band, the ceiling, the map's edge), metres:
/// positive breaks it by that much, <= 0 clears every limit by at least its absolute value.
double bare_limit_excess_m(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p);

/// What a manoeuvre leaves, as flown: the worst excess (positive: past a limit by that
/// much), and how far it flies past one. Ranked by a crash first, then by the worst (to the
/// half metre), then whether it ends clear, then by the distance past a limit: of two ways
/// out of a zone the vehicle is already in, as deep at their worst (where the vehicle is
/// now), the shorter wins.
///
/// The worst is the measure the flown track is judged by (the flown verdict: metres below
/// h_min over the equivalent map, past the lateral margin or the ceiling, and for a zone the
/// length flown inside it in one stretch), so that the escape taken is the one that leaves
/// the least by that measure (issue 31 item 7: ranked by whether it ends clear first, an
/// escape that went deeper to get out was preferred to one that stayed as shallow as where
/// the vehicle learnt of the event; and a zone entered was counted by how far inside its edge
/// the track went, not how long it flew in it).
struct Harm {
  double worst_m = -std::numeric_limits<double>::infinity();
  double past_m = 0.0;
  /// How deep into the ground or a building it flies (0: never): a crash outranks every
  /// other harm, however deep a zone the vehicle is already in.
  double collision_m = 0.0;
  /// Whether it ends clear of every limit (its settled part, the last circle, is): of two
  /// as deep at their worst, the one that gets out wins.
  bool ends_clear = true;
  static constexpr double worst_resolution_m = 0.5;
  bool clear() const noexcept { return worst_m <= 0.0 && collision_m <= 0.0; }
  /// More than any manoeuvre leaves: what the first one flown is compared with.
  static Harm worst_possible() noexcept {
    constexpr double inf = std::numeric_limits<double>::infinity();
    return {inf, 0.0, inf, false};
  }
  /// a leaves less than b.
  friend bool operator<(const Harm& a, const Harm& b) noexcept {
    if (a.collision_m < b.collision_m - worst_resolution_m) return true;
    if (a.collision_m > b.collision_m + worst_resolution_m) return false;
    if (a.worst_m < b.worst_m - worst_resolution_m) return true;
    if (a.worst_m > b.worst_m + worst_resolution_m) return false;
    if (a.ends_clear != b.ends_clear) return a.ends_clear;
    return a.past_m < b.past_m || (a.past_m == b.past_m && a.worst_m < b.worst_m);
  }
};

/// How far p is past a no-fly zone's lateral margin in the zone's band (positive: within
/// the margin or inside, by that much), or -infinity when no zone's band holds p: the part
/// of bare_limit_excess_m a zone gives.
double zone_excess_m(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p);

/// How far below the ground or a roof p is (0 above them): the physical obstacles, not
/// the threat field or zones.
double collision_depth_m(const EquivalentDigitalMap& map, const Vec3& p);

/// The pieces a manoeuvre flies before it is settled: its lead and one lap of its circle.
std::vector<PathPiece> pieces_to_judge(const EscapeManoeuvre& m, std::size_t leg);

/// What a circle settled inside a zone's margin counts as flown inside it: a hold is flown
/// until something better is found, so more than any way out.
inline constexpr double settled_inside_zone_m = 1.0e6;

/// Samples of the excess measure along a manoeuvre, metres apart.
inline constexpr double escape_sample_spacing_m = 1.0;

/// How a manoeuvre is judged: flown from the vehicle's state by the simulator's own
/// guidance and kinematics at its time step (what will be flown, transients included),
/// the track between steps sampled every escape_sample_spacing_m.
struct EscapeFlight {
  const PathGuidance& guidance;
  const PointMassKinematics& kinematics;
  double time_step_s = 0.5;
};

/// The harm of the track flown from `state` following `pieces` (as one path) to their
/// end, its settled part from piece settled_from on (the circle it ends on); stops as soon
/// as it cannot leave less than to_beat (its harm then not less).
Harm flown_harm(const EquivalentDigitalMap& map, const VehicleLimits& v, const EscapeFlight& flight,
                const VehicleState& state, std::span<const PathPiece> pieces, std::size_t settled_from,
                const Harm& to_beat = Harm::worst_possible());

struct EscapeChoice {
  bool found = false;  ///< the set was not empty
  EscapeManoeuvre manoeuvre;
  /// Its harm: clear() keeps clear of every bare limit (an escape); else the least harm
  /// the set offers.
  Harm harm = Harm::worst_possible();
};

/// The manoeuvre of the escape set (at each radius, every altitude of escape_altitudes)
/// whose worst excess is least; ties go to the first in escape_set's order.
EscapeChoice least_harmful_escape(const EquivalentDigitalMap& map, const VehicleLimits& v, const EscapeFlight& flight,
                                  const VehicleState& state, std::span<const double> radii_m, std::size_t leg);

}  // namespace uavplan::sim_detail
