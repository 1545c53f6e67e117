#pragma once
#include <cstddef>
#include <limits>
#include <span>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"
#include "uavplan/map/piece_extremum.hpp"
#include "uavplan/path/path_piece.hpp"

namespace uavplan {

struct NoFlyZone;

/// The one view of a flight area that planners, the validator and the cost use. It hides
/// where the heights come from (analytic layers, a DEM). Queries are const and
/// thread-safe for concurrent readers.
///
/// Two surfaces: the physical equivalent height of eq. 12 (what is really there), and the
/// configuration space of SPEC §4.1: the same obstacles grown horizontally by the lateral
/// margin (the height field dilated, buildings and no-fly footprints buffered), inflated
/// once when the map is built so that no planner pays for the margin per query.
class MapQuery {
 public:
  virtual ~MapQuery() = default;

  virtual const MapBounds& bounds() const = 0;
  /// Grid spacing of the underlying height data, metres.
  virtual double resolution_m() const = 0;
  /// Natural ground alone (terrain and peaks), metres above the datum: the planning
  /// ground, at or above the real ground (the analytic layers' formulas, a raster's
  /// bilinear surface under the conservative resampling) everywhere between nodes, from
  /// which clearance is measured.
  virtual double ground_height_m(double x_m, double y_m) const = 0;
  /// The low envelope of the natural ground, metres above the datum: at or below the real
  /// ground everywhere (the formulas; every raster sample within a cell). Heights above
  /// the ground that bound the vehicle from above (an above-ground ceiling) are measured
  /// from it, so that they hold over the real ground (docs/real-terrain.md, "Two envelopes
  /// of the ground").
  virtual double low_ground_height_m(double x_m, double y_m) const = 0;
  /// Physical equivalent height of eq. 12: max(terrain, peaks, threat field, buildings).
  virtual double obstacle_height_m(double x_m, double y_m) const = 0;
  /// Combined threat probability 1 - prod(1 - p_k) at a point, in [0, 1].
  virtual double threat_probability(const Vec3& p) const = 0;
  /// threat_probability at each point, into out (as many): the same values, asked once for
  /// a quadrature's samples, so a source answers them in its own loop instead of one
  /// virtual call per sample.
  virtual void threat_probabilities(std::span<const Vec3> points, std::span<double> out) const {
    for (std::size_t k = 0; k < points.size(); ++k) out[k] = threat_probability(points[k]);
  }

  /// Horizontal margin of the configuration space, metres.
  virtual double lateral_margin_m() const = 0;
  /// Configuration-space floor: the highest equivalent height within lateral_margin_m
  /// horizontally. Clearance (eq. 5 with SPEC §4.1) is measured from it.
  virtual double clearance_floor_m(double x_m, double y_m) const = 0;
  /// How far each point is inside a clearance of need_m over the floor, into shortfalls
  /// (as many): clearance_shortfall_m(need_m - (z - clearance_floor_m(x, y))), so the same
  /// values, asked once for a whole leg's samples (shortfalls holds at least as many). A
  /// source may settle what the points share once (the map: where its lazy floor is
  /// ready) and, as floor_clears, skip the obstacles that cannot raise a shortfall.
  virtual void clearance_shortfalls_m(std::span<const Vec3> points, double need_m, std::span<double> shortfalls) const {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec3& p = points[k];
      shortfalls[k] = clearance_shortfall_m(need_m - (p.z() - clearance_floor_m(p.x(), p.y())));
    }
  }
  /// A signed shortfall (need - gap) as a shortfall: 0 when clear, +inf when the floor is
  /// NaN (a void in a source is never clearance, as for the validator).
  static double clearance_shortfall_m(double need_minus_gap) noexcept {
    return need_minus_gap > 0.0 ? need_minus_gap
                                : (need_minus_gap == need_minus_gap ? 0.0 : std::numeric_limits<double>::infinity());
  }
  /// Whether z_m - clearance_floor_m(x_m, y_m) >= need_m, false for a NaN floor: the same
  /// arithmetic, so the same answer, but a source may stop at the first obstacle that
  /// decides it (a validator's point check needs no more).
  virtual bool floor_clears(double x_m, double y_m, double z_m, double need_m) const {
    return z_m - clearance_floor_m(x_m, y_m) >= need_m;
  }
  /// Largest value of floor(x(u), y(u)) - z(u) along a piece (exact on lines, bounded
  /// within PieceQuery::arc_tolerance_m on arcs).
  virtual PieceExtremum max_floor_excess(const PathPiece& piece, const PieceQuery& query) const = 0;
  /// An upper bound of the configuration-space floor over a horizontal box, metres, that
  /// lets a check settle a whole region at once (a corner's pieces). +inf when the source
  /// cannot tell cheaply, the default: the caller then checks piece by piece. A bound of
  /// the grid's nodes: the bilinear surface between them may exceed it by rounding (about
  /// an ulp), so callers keep a small slack.
  virtual double floor_upper_bound_m(const MapBounds& box) const {
    (void)box;
    return std::numeric_limits<double>::infinity();
  }
  /// Largest value of obstacle_height_m(x(u), y(u)) - z(u) along a piece: the physical
  /// surface, without the margin (exact like max_floor_excess). With it the validator
  /// tells a vertical clearance violation from a lateral one.
  virtual PieceExtremum max_obstacle_excess(const PathPiece& piece, const PieceQuery& query) const = 0;
  /// Largest height above the low ground (low_ground_height_m) along a piece, for a ceiling
  /// above ground: exact on lines, bounded on arcs like max_floor_excess.
  virtual PieceExtremum max_height_above_ground(const PathPiece& piece, const PieceQuery& query) const = 0;
  /// Every no-fly zone (physical footprints; buffer them by lateral_margin_m).
  virtual std::span<const NoFlyZone> no_fly_zones() const = 0;
  /// The first no-fly zone whose footprint grown by lateral_margin_m holds p with p's
  /// altitude inside its band widened by band_allowance_m, or nullptr.
  virtual const NoFlyZone* no_fly_zone_at(const Vec3& p, double band_allowance_m) const = 0;
  /// Horizontal distance from p to the nearest physical obstacle (terrain, threat field,
  /// building) that rises above level_m, searched out to search_m (search_m when none is
  /// closer). For reports: how far inside the margin a lateral violation is.
  virtual double obstacle_distance_m(const Vec3& p, double level_m, double search_m) const = 0;
};

}  // namespace uavplan
