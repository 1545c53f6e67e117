#include "uavplan/plot/altitude_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavplan::plot {

namespace {

void push_sample(AltitudeProfile& profile, const MapQuery& map, const Vec3& p, double s) {
  profile.distance_m.push_back(s);
  profile.altitude_m.push_back(p.z());
  profile.ground_m.push_back(map.ground_height_m(p.x(), p.y()));
  profile.low_ground_m.push_back(map.low_ground_height_m(p.x(), p.y()));
  profile.equivalent_m.push_back(map.obstacle_height_m(p.x(), p.y()));
}

}  // namespace

AltitudeProfile sample_altitude_profile(const MapQuery& map, std::span<const Vec3> path, double step_m) {
  AltitudeProfile profile;
  if (path.empty()) return profile;
  if (!(step_m > 0.0)) step_m = map.resolution_m();
  double s = 0.0;
  push_sample(profile, map, path[0], s);
  profile.vertex_distance_m.push_back(0.0);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec3& a = path[k - 1];
    const Vec3& b = path[k];
    const double length = (horizontal(b) - horizontal(a)).norm();
    const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil(length / step_m)));
    for (std::size_t m = 1; m <= pieces; ++m) {
      const double t = double(m) / double(pieces);
      push_sample(profile, map, a + t * (b - a), s + t * length);
    }
    s += length;
    profile.vertex_distance_m.push_back(s);
  }
  return profile;
}

double distance_along_path_m(std::span<const Vec3> path, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  double s = 0.0;
  if (path.size() == 1) return 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a = horizontal(path[k - 1]);
    const Vec2 b = horizontal(path[k]);
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - p).norm();
    if (d < best) {
      best = d;
      best_s = s + t * std::sqrt(len2);
    }
    s += std::sqrt(len2);
  }
  return best_s;
}

}  // namespace uavplan::plot
