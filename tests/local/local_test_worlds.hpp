#pragma once
// Small hand-built worlds for the local replanner tests: a reference flying east along
// y = 10 km at 200 m, and one obstacle across it.
#include <cstdint>
#include <utility>

#include "../planners/test_worlds.hpp"
#include "uavplan/local/local_replanner.hpp"

namespace uavplan::test {

/// A map spec and vehicle as a Mission (test::World: the facade owns what a LocalProblem
/// borrows), with the local reference of these tests. A threat that pops up is in the
/// spec it is built from: the map fuses a threat at run time with the values a map built
/// with it has (EquivalentDigitalMap::add_threat), so the tests need no map of their own
/// to change.
struct LocalWorld : World {
  LocalWorld(MapSpec spec, VehicleLimits limits, CostWeights weights = {}) : World(std::move(spec), limits, weights) {}

  /// approach_from -> local_start ... local_goal -> depart_to along y = 10 km at 200 m.
  LocalProblem problem(double budget_s = 30.0, std::uint64_t seed = 1) const {
    const Vec3 a(2000, 10000, 200), s(4000, 10000, 200), g(16000, 10000, 200), d(18000, 10000, 200);
    return LocalProblem{*map, vehicle, *validator, *cost, a, s, g, d, 1.5 * (g - s).norm(), budget_s, seed};
  }
};

inline MapSpec flat_20km() {
  MapSpec spec;
  spec.bounds = {0.0, 20000.0, 0.0, 20000.0};
  spec.resolution_m = 100.0;
  return spec;
}

inline VehicleLimits ceiling_1000() {
  VehicleLimits v;
  v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
  return v;
}

/// A low ridge across the whole map at x = 10 km: 300 m high, clear space above.
inline MapSpec ridge_world() {
  MapSpec spec = flat_20km();
  spec.peaks.push_back(Peak{"ridge", 10000, 10000, 300, 800, 1e6});
  return spec;
}

/// A pop-up threat on top of the reference's local start (4 km, 10 km), far higher than
/// it flies.
inline MapSpec threat_on_start_world() {
  MapSpec spec = flat_20km();
  spec.threats.push_back(Threat{"popup", 4000, 10000, 900, 1.0, 4.0, 4.0, 1.0});
  return spec;
}

/// A 2000 m tower (above the 1000 m ceiling) on the reference at x = 10 km.
inline MapSpec tower_world() {
  MapSpec spec = flat_20km();
  spec.peaks.push_back(Peak{"tower", 10000, 10000, 2000, 1000, 1000});
  return spec;
}

}  // namespace uavplan::test
