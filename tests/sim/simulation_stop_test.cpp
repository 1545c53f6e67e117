// A stop request (StopToken) ends a flight at the next step, as the simulated-time limit
// would, and says so (docs/robustness.md).
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "sim_test_support.hpp"
#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {
namespace {

TEST(SimulationStop, AStopRequestEndsTheFlightAtOnce) {
  const VehicleLimits vehicle = test::test_vehicle();
  const EquivalentDigitalMap map{test::flat_spec(), vehicle.certified_lateral_margin_m()};
  const std::vector<Vec3> ref{{1000, 0, 300}, {20000, 0, 300}, {36000, -3000, 300}};
  std::atomic<int> flag{0};
  SimulationOptions options;
  options.stop = StopToken(&flag);
  const FlightSimulator sim(map, vehicle, CostWeights{}, options);
  const SimulationResult full = sim.run(ref, {}, nullptr, nullptr, 1);
  ASSERT_EQ(full.status, MissionStatus::GoalReached) << full.reason;

  flag = 2;
  const SimulationResult stopped = sim.run(ref, {}, nullptr, nullptr, 1);
  EXPECT_EQ(stopped.status, MissionStatus::TimeLimit);
  EXPECT_NE(stopped.reason.find("stopped on request"), std::string::npos) << stopped.reason;
  EXPECT_LE(stopped.flown.size(), 2u);
  EXPECT_LT(stopped.flown.size(), full.flown.size());
}

}  // namespace
}  // namespace uavplan
