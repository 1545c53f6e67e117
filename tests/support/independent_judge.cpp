#include "independent_judge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace uavplan::test_support {

namespace {

// ---- eq. 8: written out here from the coefficients, not through AnalyticTerrain ----

double base_value(const BaseTerrain& t, double X, double Y) {
  const double rho = std::sqrt(X * X + Y * Y);
  return t.scale_m * (std::sin(Y + t.a) + t.b * std::sin(X) + t.c * std::cos(t.d * rho) + t.e * std::cos(Y) +
                      t.f * std::sin(t.g * rho) + t.offset);
}

// |grad| of eq. 8 in metres per metre: the gradient of each term bounded by its
// amplitude times its frequency.
double base_slope_bound(const BaseTerrain& t, double unit_m) {
  const double xy = std::hypot(std::abs(t.b), 1.0 + std::abs(t.e));
  return std::abs(t.scale_m) / unit_m * (xy + std::abs(t.c * t.d) + std::abs(t.f * t.g));
}

double peak_value(const Peak& p, double x, double y) {
  const double u = (x - p.x_m) / p.x_decay_m, v = (y - p.y_m) / p.y_decay_m;
  return p.height_m * std::exp(-(u * u + v * v));
}

double threat_value(const Threat& t, double x, double y, double unit_m) {
  const double dx = (x - t.x_m) / unit_m, dy = (y - t.y_m) / unit_m;
  return t.alpha / std::pow(t.b + t.c * dx * dx + t.d * dy * dy, t.n);
}

// The point of the box [x0, x1] x [y0, y1] nearest (c), or farthest from it.
double nearest(double c, double lo, double hi) { return std::clamp(c, lo, hi); }
double farthest(double c, double lo, double hi) { return std::abs(c - lo) > std::abs(c - hi) ? lo : hi; }

struct Box {
  double x0, x1, y0, y1;
};

// Each feature falls off from its centre, so over a box it is largest at the box point
// nearest the centre (a positive feature) or farthest from it (a negative one).
double peak_box_max(const Peak& p, const Box& b) {
  const bool up = p.height_m >= 0.0;
  const double x = up ? nearest(p.x_m, b.x0, b.x1) : farthest(p.x_m, b.x0, b.x1);
  const double y = up ? nearest(p.y_m, b.y0, b.y1) : farthest(p.y_m, b.y0, b.y1);
  return peak_value(p, x, y);
}

double threat_box_max(const Threat& t, const Box& b, double unit_m) {
  const bool up = t.alpha >= 0.0;
  const double x = up ? nearest(t.x_m, b.x0, b.x1) : farthest(t.x_m, b.x0, b.x1);
  const double y = up ? nearest(t.y_m, b.y0, b.y1) : farthest(t.y_m, b.y0, b.y1);
  return threat_value(t, x, y, unit_m);
}

struct Active {
  std::vector<const Threat*> threats;
  std::vector<const NoFlyZone*> zones;
};

Active active_at(const Scenario& s, double t_s) {
  Active a;
  for (const Threat& t : s.map.threats) a.threats.push_back(&t);
  for (const NoFlyZone& z : s.map.no_fly_zones) a.zones.push_back(&z);
  for (const PopUpEvent& e : s.events) {
    if (e.appear_time_s > t_s) continue;
    if (e.threat) a.threats.push_back(&*e.threat);
    if (e.no_fly_zone) a.zones.push_back(&*e.no_fly_zone);
  }
  return a;
}

double field_at(const Scenario& s, const Active& a, double x, double y) {
  double f = 0.0;
  for (const Threat* t : a.threats) f += threat_value(*t, x, y, s.map.horizontal_unit_m);
  return f;
}

double floor_at(const Scenario& s, const Active& a, double x, double y) {
  return std::max(analytic_ground_m(s, x, y), field_at(s, a, x, y));
}

// An upper bound of the floor (ground and field) over a box.
double floor_box_max(const Scenario& s, const Active& a, const Box& b, double base_slope) {
  double ground = -std::numeric_limits<double>::infinity();
  if (s.map.base_terrain) {
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    const double u = s.map.horizontal_unit_m;
    ground = base_value(*s.map.base_terrain, cx / u, cy / u) + base_slope * std::hypot(b.x1 - cx, b.y1 - cy);
  }
  double peaks = 0.0;
  for (const Peak& p : s.map.peaks) peaks += peak_box_max(p, b);
  if (!s.map.base_terrain) ground = peaks;  // no base terrain: eq. 9 alone (0 without peaks)
  ground = std::max(ground, peaks);
  double field = 0.0;
  for (const Threat* t : a.threats) field += threat_box_max(*t, b, s.map.horizontal_unit_m);
  return std::max(ground, field);
}

void keep_worst(JudgeWorst& w, double amount, double t, const Vec3& p, const std::string& what) {
  if (amount > w.amount_m) w = {amount, t, p, what};
}

double distance_to_zone_edge(const NoFlyZone& z, const Vec2& p, bool& inside) {
  if (z.shape == NoFlyZone::Shape::Circle) {
    const double d = (p - z.centre).norm() - z.radius_m;
    inside = d <= 0.0;
    return std::abs(d);
  }
  inside = encloses(z.polygon, p);
  return distance_to_ring_m(z.polygon, p);
}

}  // namespace

double analytic_ground_m(const Scenario& s, double x_m, double y_m) {
  double peaks = 0.0;
  for (const Peak& p : s.map.peaks) peaks += peak_value(p, x_m, y_m);
  if (!s.map.base_terrain) return peaks;
  const double u = s.map.horizontal_unit_m;
  return std::max(base_value(*s.map.base_terrain, x_m / u, y_m / u), peaks);
}

double analytic_threat_field_m(const Scenario& s, double x_m, double y_m, double t_s) {
  return field_at(s, active_at(s, t_s), x_m, y_m);
}

bool encloses(std::span<const Vec2> ring, const Vec2& p) {
  // The winding number, from the signed crossings of a rightward ray.
  int winding = 0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    const double cross = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && cross > 0.0) ++winding;
    } else if (b.y() <= p.y() && cross < 0.0) {
      --winding;
    }
  }
  return winding != 0;
}

double distance_to_ring_m(std::span<const Vec2> ring, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + u * ab)).norm());
  }
  return best;
}

bool JudgeReport::safe(double tol) const noexcept {
  const bool range_ok = max_range_m <= 0.0 || length_m <= max_range_m + tol;
  return below_clearance.amount_m <= tol && lateral.amount_m <= tol && zone_depth.amount_m <= tol &&
         zone_margin.amount_m <= tol && above_ceiling.amount_m <= tol && out_of_bounds.amount_m <= tol && range_ok;
}

std::string JudgeReport::describe(double tol) const {
  std::ostringstream out;
  auto one = [&](const char* name, const JudgeWorst& w) {
    if (w.amount_m <= tol) return;
    out << name << " by " << w.amount_m << " m at t = " << w.t_s << " s (" << w.where.x() << ", " << w.where.y() << ", "
        << w.where.z() << ")" << (w.what.empty() ? "" : " [" + w.what + "]") << "; ";
  };
  one("below h_min", below_clearance);
  one("inside the lateral margin", lateral);
  one("inside a zone", zone_depth);
  one("inside a zone's margin", zone_margin);
  one("above the ceiling", above_ceiling);
  one("out of the map", out_of_bounds);
  if (max_range_m > 0.0 && length_m > max_range_m + tol) {
    out << "over the range by " << length_m - max_range_m << " m; ";
  }
  return out.str();
}

JudgeReport judge_independently(const Scenario& s, std::span<const Vec3> points, std::span<const double> times_s,
                                double max_range_m, const JudgeOptions& o) {
  JudgeReport r;
  r.max_range_m = max_range_m;
  const VehicleLimits& v = s.vehicle;
  const double h_min = v.min_clearance_m;
  const double margin = v.min_lateral_clearance_m;
  const double base_slope = s.map.base_terrain ? base_slope_bound(*s.map.base_terrain, s.map.horizontal_unit_m) : 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) r.length_m += (points[i] - points[i - 1]).norm();

  auto judge_point = [&](const Vec3& p, double t) {
    const Active a = active_at(s, t);
    const Vec2 q = horizontal(p);
    const MapBounds& b = s.map.bounds;
    const double outside = std::max({b.x_min_m - q.x(), q.x() - b.x_max_m, b.y_min_m - q.y(), q.y() - b.y_max_m});
    keep_worst(r.out_of_bounds, outside, t, p, "map bounds");
    // Vertical: ground, field, roofs.
    double floor = floor_at(s, a, q.x(), q.y());
    std::string floor_what = "ground or threat field";
    for (const Building& bd : s.map.buildings) {
      if (bd.height_m > floor && encloses(bd.footprint, q)) {
        floor = bd.height_m;
        floor_what = "roof of " + bd.name;
      }
    }
    r.min_clearance_m = std::min(r.min_clearance_m, p.z() - floor);
    keep_worst(r.below_clearance, h_min - (p.z() - floor), t, p, floor_what);
    // The ceiling.
    if (v.ceiling.reference == Ceiling::Reference::AboveDatum) {
      keep_worst(r.above_ceiling, p.z() - v.ceiling.value_m, t, p, "ceiling above the datum");
    } else if (v.ceiling.reference == Ceiling::Reference::AboveGround) {
      keep_worst(r.above_ceiling, p.z() - analytic_ground_m(s, q.x(), q.y()) - v.ceiling.value_m, t, p,
                 "ceiling above the ground");
    }
    // Zones in their band: depth inside, and the lateral margin outside.
    for (const NoFlyZone* z : a.zones) {
      if (p.z() < z->floor_m || p.z() > z->ceiling_m) continue;
      bool inside = false;
      const double d = distance_to_zone_edge(*z, q, inside);
      keep_worst(r.zone_depth, inside ? d : -d, t, p, z->name);
      if (margin > 0.0) keep_worst(r.zone_margin, inside ? margin + d : margin - d, t, p, z->name);
    }
    if (!(margin > 0.0)) return;
    // Lateral: walls standing above z - h_min within the margin.
    const double level = p.z() - h_min;
    for (const Building& bd : s.map.buildings) {
      if (!(bd.height_m > level)) continue;
      const double d = encloses(bd.footprint, q) ? 0.0 : distance_to_ring_m(bd.footprint, q);
      if (d < margin) keep_worst(r.lateral, margin - d, t, p, "wall of " + bd.name);
    }
    // Lateral: ground or field above z - h_min within the margin. Bounded over the box
    // first (exact per feature); sampled on discs only where the bound does not clear.
    const Box box{q.x() - margin, q.x() + margin, q.y() - margin, q.y() + margin};
    if (floor_box_max(s, a, box, base_slope) <= level + o.tolerance_m) return;
    const int rings = std::max(2, int(std::ceil(margin / o.disc_spacing_m)));
    for (int k = 0; k <= rings; ++k) {
      const double rho = margin * k / rings;
      const int around = k == 0 ? 1 : std::max(8, int(std::ceil(2.0 * std::numbers::pi * rho / o.disc_spacing_m)));
      bool hit = false;
      for (int m = 0; m < around && !hit; ++m) {
        const double phi = 2.0 * std::numbers::pi * m / around;
        const double x = q.x() + rho * std::cos(phi), y = q.y() + rho * std::sin(phi);
        hit = floor_at(s, a, x, y) > level + o.tolerance_m;
      }
      if (hit) {
        keep_worst(r.lateral, margin - rho, t, p, "ground or threat field beside");
        break;
      }
    }
  };

  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points[i + 1];
    const double len = (b - a).norm();
    const int steps = std::max(1, int(std::ceil(len / o.spacing_m)));
    for (int k = 0; k < steps; ++k) {
      const double u = double(k) / steps;
      judge_point(a + u * (b - a), times_s[i] + u * (times_s[i + 1] - times_s[i]));
    }
  }
  if (!points.empty()) judge_point(points.back(), times_s.back());
  return r;
}

}  // namespace uavplan::test_support
