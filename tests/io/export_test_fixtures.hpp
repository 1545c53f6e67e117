#pragma once
// A small scenario and run result shared by the export tests: an origin away from the
// equator and the prime meridian, static and pop-up no-fly zones of every kind, and
// waypoints spread over tens of kilometres so curvature matters.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan::test {

inline Scenario export_scenario() {
  Scenario s;
  s.name = "export <test> & \"quotes\"";
  s.source = "export-fixture.yaml";
  s.origin = GeoOrigin{40.122269, -105.170967, 1543.08};
  s.vehicle.speed_mps = 42.0;
  s.map.bounds = {0.0, 40000.0, 0.0, 25000.0};
  s.start = Vec3(2000.0, 2000.0, 1800.0);
  s.goal = Vec3(35000.0, 20000.0, 2200.0);

  NoFlyZone polygon;  // clockwise on purpose: exports must turn it counter-clockwise
  polygon.name = "range & <danger>";
  polygon.shape = NoFlyZone::Shape::Polygon;
  polygon.polygon = {{10000.0, 8000.0}, {10000.0, 12000.0}, {14000.0, 12000.0}, {14000.0, 8000.0}};
  s.map.no_fly_zones.push_back(polygon);

  NoFlyZone banded;
  banded.name = "banded circle";
  banded.shape = NoFlyZone::Shape::Circle;
  banded.centre = Vec2(25000.0, 15000.0);
  banded.radius_m = 2500.0;
  banded.floor_m = 1000.0;
  banded.ceiling_m = 3000.0;
  s.map.no_fly_zones.push_back(banded);

  PopUpEvent event;
  event.name = "atc closure";
  event.appear_time_s = 120.0;
  event.detection = PopUpEvent::Detection::Broadcast;
  NoFlyZone closure;
  closure.name = "closure";
  closure.shape = NoFlyZone::Shape::Circle;
  closure.centre = Vec2(30000.0, 5000.0);
  closure.radius_m = 1200.0;
  event.no_fly_zone = closure;
  s.events.push_back(event);

  PopUpEvent threat_event;  // threats are not no-fly zones: not exported as zones
  threat_event.name = "radar";
  threat_event.threat = Threat{"radar", 20000.0, 10000.0, 100.0, 1.0, 1.0, 1.0, 1.0};
  s.events.push_back(threat_event);
  return s;
}

inline Trajectory export_waypoints() {
  Trajectory t;
  t.points = {Vec3(2000.0, 2000.0, 1800.0),   Vec3(6000.5, 3500.25, 1850.0),  Vec3(9000.0, 14000.0, 1999.123),
              Vec3(18000.0, 17500.0, 2300.0), Vec3(26000.0, 22000.0, 3100.5), Vec3(31000.0, 21000.0, 2500.0),
              Vec3(35000.0, 20000.0, 2200.0)};
  return t;
}

/// A fresh, empty directory under the system temporary directory, removed again at the
/// end of the test; unique per process so concurrent test runs (two build trees,
/// ctest -j) never share one.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("uavplan_export_tests_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  operator const std::filesystem::path&() const noexcept { return path_; }
  friend std::filesystem::path operator/(const ScratchDirectory& dir, const std::filesystem::path& name) {
    return dir.path_ / name;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace uavplan::test
