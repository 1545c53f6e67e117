// The oracle of what is reachable when nothing is certified (issue 31 item 7), script-only
// (scripts/least_harm_table.py): from the state in which the vehicle learnt of the event,
// a brute-force search over its feasible manoeuvres, piecewise constant over the next
// segments (turn rate -w, -w/2, 0, w/2, w; altitude aimed at the ceiling, held, or 150 m
// down, at the climb limit, the pitch changed at the pitch-rate limit), each then held for
// a minute more, integrated with kinematics of its own and measured with arithmetic of its
// own: the worst of h_min less the clearance over max(ground, the threat fields of eq. 10
// summed, roofs) and of the length flown in one stretch inside a zone's lateral margin in
// its band, from the moment the event appeared (what was flown before the vehicle learnt
// of it counts too). Branch and bound on the worst so far: the least found is exact for
// this grid of manoeuvres. It leaves out the lateral margin to ground and walls (the
// flown verdict's dilation), so over the same track it reads at most the verdict's depth:
// a lower bound of what any of these manoeuvres leaves.
//
//   uavplan_least_harm_oracle EVENT.yaml DETECTION_TIME_S [TRACK.csv ...]
//
// prints one JSON object: the least depth ("oracle"), whether that manoeuvre ends clear,
// the depth already reached when the vehicle learnt ("at_detection"), the manoeuvre, and
// the same measure over each trajectory.csv given (from the event's appearance on).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "independent_judge.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

using test_support::analytic_ground_m;
using test_support::analytic_threat_field_m;
using test_support::encloses;

/// The oracle's depth at a point: buildings looked up through boxes in 100 m buckets.
class Depth {
 public:
  explicit Depth(const Scenario& s) : s_(s) {
    if (s.map.elevation) map_ = shared_planning_map(s);
    const MapBounds& b = s.map.bounds;
    nx_ = std::max(1, int(std::ceil((b.x_max_m - b.x_min_m) / cell_m)));
    ny_ = std::max(1, int(std::ceil((b.y_max_m - b.y_min_m) / cell_m)));
    buckets_.resize(std::size_t(nx_) * std::size_t(ny_));
    for (std::size_t k = 0; k < s.map.buildings.size(); ++k) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const Vec2& v : s.map.buildings[k].footprint) {
        x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x()), y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
      }
      for (int i = cx(x0); i <= cx(x1); ++i) {
        for (int j = cy(y0); j <= cy(y1); ++j)
          buckets_[std::size_t(j) * std::size_t(nx_) + std::size_t(i)].push_back(k);
      }
    }
    zones_ = s.map.no_fly_zones;
    zone_appear_.assign(zones_.size(), -std::numeric_limits<double>::infinity());
    for (const PopUpEvent& e : s.events) {
      if (!e.no_fly_zone) continue;
      zones_.push_back(*e.no_fly_zone);
      zone_appear_.push_back(e.appear_time_s);
    }
  }
  /// h_min less the clearance over ground, field and roofs at t (positive: below h_min).
  double below_m(const Vec3& p, double t) const {
    const double ground = map_ ? map_->ground_height_m(p.x(), p.y()) : analytic_ground_m(s_, p.x(), p.y());
    double top = std::max(ground, analytic_threat_field_m(s_, p.x(), p.y(), t));
    const int i = cx(p.x()), j = cy(p.y());
    for (const std::size_t k : buckets_[std::size_t(j) * std::size_t(nx_) + std::size_t(i)]) {
      const Building& b = s_.map.buildings[k];
      if (b.height_m > top && encloses(b.footprint, horizontal(p))) top = b.height_m;
    }
    const double ceiling = s_.vehicle.ceiling.reference == Ceiling::Reference::AboveDatum
                               ? p.z() - s_.vehicle.ceiling.value_m
                               : -std::numeric_limits<double>::infinity();
    return std::max(s_.vehicle.min_clearance_m - (p.z() - top), ceiling);
  }
  /// Inside a zone (grown by the lateral margin) in its band at t.
  bool in_zone(const Vec3& p, double t) const {
    const double margin = s_.vehicle.min_lateral_clearance_m;
    for (std::size_t k = 0; k < zones_.size(); ++k) {
      const NoFlyZone& z = zones_[k];
      if (t < zone_appear_[k] || p.z() < z.floor_m || p.z() > z.ceiling_m) continue;
      if (z.shape == NoFlyZone::Shape::Circle) {
        if ((horizontal(p) - z.centre).norm() <= z.radius_m + margin) return true;
      } else if (encloses(z.polygon, horizontal(p)) ||
                 test_support::distance_to_ring_m(z.polygon, horizontal(p)) <= margin) {
        return true;
      }
    }
    return false;
  }
  bool has_zones() const { return !zones_.empty(); }

 private:
  static constexpr double cell_m = 100.0;
  int cx(double x) const { return std::clamp(int((x - s_.map.bounds.x_min_m) / cell_m), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(int((y - s_.map.bounds.y_min_m) / cell_m), 0, ny_ - 1); }
  const Scenario& s_;
  std::shared_ptr<const EquivalentDigitalMap> map_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> buckets_;
  std::vector<NoFlyZone> zones_;
  std::vector<double> zone_appear_;
};

/// The worst so far along a track, zones counted by the stretch flown inside.
struct Tally {
  double worst = -std::numeric_limits<double>::infinity();
  double run_m = 0.0;
  bool inside = false;
  void add(const Depth& d, const Vec3& p, double t, double since_m) {
    worst = std::max(worst, d.below_m(p, t));
    if (d.has_zones()) {
      const bool now = d.in_zone(p, t);
      run_m = now ? run_m + (inside ? since_m : 0.0) : 0.0;
      inside = now;
      worst = std::max(worst, run_m);
    }
  }
};

struct State {
  Vec3 p;
  double yaw, pitch, t;
  Tally tally;
};

struct Search {
  const Scenario& s;
  const Depth& depth;
  static constexpr int segments = 4;
  static constexpr double segment_s = 6.0, hold_s = 60.0, dt = 0.25;
  double best = std::numeric_limits<double>::infinity();
  bool best_ends_clear = false;
  std::string best_text;
  std::vector<int> choice;

  /// Flies `seconds` at turn rate r towards altitude target; false once it cannot beat best.
  bool fly(State& x, double r, double target, double seconds) const {
    const VehicleLimits& v = s.vehicle;
    for (double flown = 0.0; flown < seconds - 1e-9; flown += dt) {
      const double want = std::clamp((target - x.p.z()) / (2.0 * v.speed_mps), -v.max_climb_rad, v.max_climb_rad);
      x.pitch += std::clamp(want - x.pitch, -v.max_pitch_rate_radps * dt, v.max_pitch_rate_radps * dt);
      const double mid = x.yaw + 0.5 * r * dt;
      x.p += v.speed_mps * dt *
             Vec3(std::cos(x.pitch) * std::cos(mid), std::cos(x.pitch) * std::sin(mid), std::sin(x.pitch));
      x.yaw += r * dt;
      x.t += dt;
      x.tally.add(depth, x.p, x.t, v.speed_mps * dt * std::cos(x.pitch));
      if (x.tally.worst >= best) return false;
    }
    return true;
  }
  void dfs(const State& x, int level, double start_z) {
    const VehicleLimits& v = s.vehicle;
    const double w = v.max_yaw_rate_radps;
    const double rates[] = {-w, -0.5 * w, 0.0, 0.5 * w, w};
    double top = start_z + 200.0;
    if (v.ceiling.reference == Ceiling::Reference::AboveDatum) top = v.ceiling.value_m - 2.0;
    const double targets[] = {top, start_z, start_z - 150.0};
    for (int a = 0; a < 3; ++a) {
      for (int r = 0; r < 5; ++r) {
        State y = x;
        choice.push_back(a * 5 + r);
        bool alive = fly(y, rates[r], targets[a], segment_s);
        if (alive && level + 1 < segments) {
          dfs(y, level + 1, start_z);
        } else if (alive) {
          // Held for a minute more: where the manoeuvre leads; its last 10 s say whether
          // it ends clear.
          State tail = y;
          if (fly(tail, rates[r], targets[a], hold_s - 10.0)) {
            State last = tail;
            last.tally.worst = -std::numeric_limits<double>::infinity();
            fly(last, rates[r], targets[a], 10.0);
            const double total = std::max(tail.tally.worst, last.tally.worst);
            if (total < best) {
              best = total;
              best_ends_clear = last.tally.worst <= 0.0;
              std::ostringstream text;
              for (const int c : choice) {
                text << (c / 5 == 0 ? "up" : c / 5 == 1 ? "level" : "down") << ":" << (c % 5 - 2) << " ";
              }
              best_text = text.str();
            }
          }
        }
        choice.pop_back();
      }
    }
  }
};

struct Sample {
  Vec3 p;
  double t, yaw, pitch;
};

std::vector<Sample> read_track(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // x,y,z,t,yaw,pitch,...
  std::vector<Sample> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    double f[6];
    char comma;
    for (int k = 0; k < 6; ++k) {
      ss >> f[k];
      if (k < 5) ss >> comma;
    }
    out.push_back({Vec3(f[0], f[1], f[2]), f[3], f[4], f[5]});
  }
  return out;
}

/// The measure over a flown track from the event's appearance to (at most) `until`.
Tally measure(const Depth& d, const std::vector<Sample>& track, double appear, double until) {
  Tally tally;
  const Sample* last = nullptr;
  for (const Sample& x : track) {
    if (x.t < appear) continue;
    if (x.t > until + 1e-9) break;
    tally.add(d, x.p, x.t, last ? (horizontal(x.p) - horizontal(last->p)).norm() : 0.0);
    last = &x;
  }
  return tally;
}

}  // namespace
}  // namespace uavplan

int main(int argc, char** argv) {
  using namespace uavplan;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s EVENT.yaml DETECTION_TIME_S [TRACK.csv ...]\n", argv[0]);
    return 2;
  }
  const Scenario s = load_scenario_file(argv[1]);
  const double detected = std::stod(argv[2]);
  double appear = std::numeric_limits<double>::infinity();
  for (const PopUpEvent& e : s.events) appear = std::min(appear, e.appear_time_s);
  const Depth depth(s);
  std::vector<double> tracks;
  Search search{s, depth, std::numeric_limits<double>::infinity(), false, {}, {}};
  double at_detection = -std::numeric_limits<double>::infinity();
  for (int k = 3; k < argc; ++k) {
    const std::vector<Sample> track = read_track(argv[k]);
    tracks.push_back(measure(depth, track, appear, 1e300).worst);
    if (k == 3 && !track.empty()) {
      // The vehicle's state when it learnt: the last sample at or before the detection.
      std::size_t i = 0;
      while (i + 1 < track.size() && track[i + 1].t <= detected + 1e-9) ++i;
      const Tally prefix = measure(depth, track, appear, track[i].t);
      at_detection = prefix.worst;
      State start{track[i].p, track[i].yaw, track[i].pitch, track[i].t, prefix};
      search.dfs(start, 0, start.p.z());
    }
  }
  std::printf(
      "{\"oracle\": %.3f, \"oracle_ends_clear\": %s, \"at_detection\": %.3f, \"manoeuvre\": \"%s\", \"tracks\": [",
      std::max(0.0, search.best), search.best_ends_clear ? "true" : "false", std::max(0.0, at_detection),
      search.best_text.c_str());
  for (std::size_t k = 0; k < tracks.size(); ++k) std::printf("%s%.3f", k ? ", " : "", std::max(0.0, tracks[k]));
  std::printf("]}\n");
  return 0;
}
