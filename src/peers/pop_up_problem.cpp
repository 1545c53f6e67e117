#include "uavplan/peers/pop_up_problem.hpp"

#include <stdexcept>
#include <string_view>

#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/sim/flight_simulator.hpp"

namespace uavplan {

namespace {

/// DE that keeps a copy of the first problem it is given.
class RecordingReplanner final : public LocalReplanner {
 public:
  std::string_view name() const override { return de_.name(); }
  LocalResult replan(const LocalProblem& problem) override {
    if (!first_) {
      const auto* map = dynamic_cast<const EquivalentDigitalMap*>(&problem.map);
      if (map == nullptr) throw std::logic_error("capture_first_local_problem: unexpected map type");
      first_ = std::make_unique<CapturedLocalProblem>(problem, *map);
    }
    return de_.replan(problem);
  }
  std::unique_ptr<CapturedLocalProblem> take() { return std::move(first_); }

 private:
  DeLocalReplanner de_;
  std::unique_ptr<CapturedLocalProblem> first_;
};

}  // namespace

CapturedLocalProblem::CapturedLocalProblem(const LocalProblem& seen, const EquivalentDigitalMap& map_then)
    : map_(map_then),
      vehicle_(seen.vehicle),
      validator_(map_, vehicle_, ValidatorOptions{seen.validator.path_model()}),
      cost_(map_, seen.cost.weights()),
      approach_from_(seen.approach_from),
      local_start_(seen.local_start),
      local_goal_(seen.local_goal),
      depart_to_(seen.depart_to),
      max_length_m_(seen.max_length_m),
      time_budget_s_(seen.time_budget_s),
      seed_(seen.seed),
      window_scale_(seen.window_scale) {}

LocalProblem CapturedLocalProblem::problem() const {
  LocalProblem p{map_,        vehicle_,   validator_,    cost_,          approach_from_, local_start_,
                 local_goal_, depart_to_, max_length_m_, time_budget_s_, seed_,          window_scale_};
  return p;
}

std::unique_ptr<CapturedLocalProblem> capture_first_local_problem(const Scenario& scenario,
                                                                  const EquivalentDigitalMap& map,
                                                                  std::span<const Vec3> reference, std::uint64_t seed) {
  RecordingReplanner recorder;
  const FlightSimulator simulator(map, scenario.vehicle, scenario.cost);
  (void)simulator.run(reference, scenario.events, &recorder, nullptr, seed);
  return recorder.take();
}

}  // namespace uavplan
