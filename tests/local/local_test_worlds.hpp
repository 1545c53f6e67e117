#pragma once
// Small hand-built worlds for the local replanner tests: a reference flying east along
// y = 10 km at 200 m, and one obstacle across it.
#include <memory>
#include <utility>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/local/local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan::test {

/// Owns everything a LocalProblem borrows.
struct LocalWorld {
  std::unique_ptr<EquivalentDigitalMap> map;
  VehicleLimits vehicle;
  std::unique_ptr<TrajectoryValidator> validator;
  std::unique_ptr<CostModel> cost;

  LocalWorld(MapSpec spec, VehicleLimits limits, CostWeights weights = {})
      : map(std::make_unique<EquivalentDigitalMap>(std::move(spec), limits.certified_lateral_margin_m())),
        vehicle(limits),
        validator(std::make_unique<TrajectoryValidator>(*map, vehicle)),
        cost(std::make_unique<CostModel>(*map, weights)) {}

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

/// A 2000 m tower (above the 1000 m ceiling) on the reference at x = 10 km.
inline MapSpec tower_world() {
  MapSpec spec = flat_20km();
  spec.peaks.push_back(Peak{"tower", 10000, 10000, 2000, 1000, 1000});
  return spec;
}

}  // namespace uavplan::test
