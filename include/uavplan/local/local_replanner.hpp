#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/stop_token.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

/// A local repair: replace the reference between local_start and local_goal with a
/// detour that joins the reference at both ends within the turn limit.
struct LocalProblem {
  const MapQuery& map;  ///< the map as known now (pop-up threats fused in)
  const VehicleLimits& vehicle;
  const TrajectoryValidator& validator;
  const CostModel& cost;
  /// Where the straight flown into local_start begins (for the join turn): the waypoint
  /// before it, or the vehicle itself when the start lies on the leg it flies. The leg
  /// from it is a remainder, so it may be shorter than l_min (validate with
  /// first_leg_may_be_short); only the join's fillet must fit on it.
  Vec3 approach_from;
  Vec3 local_start;
  Vec3 local_goal;
  Vec3 depart_to;  ///< reference waypoint after local_goal (for the join turn)
  /// Longest detour allowed (remaining range budget), metres.
  double max_length_m;
  /// Wall-clock budget for real-time use.
  double time_budget_s = 0.05;
  std::uint64_t seed = 1;
  /// Widens a replanner's search window (DE: its automatic lateral bound) when retrying
  /// from a hold after a normal attempt failed.
  double window_scale = 1.0;
  /// Multiplies the counts that bound a replanner's work (DE: its generations, the give-up
  /// of a frame with nothing feasible, the lattice search's expansions) when retrying from
  /// a hold, where the vehicle loiters in a validated circle and a retry may search longer
  /// than a decision in flight. Below 1 (or not finite) reads as 1.
  double work_scale = 1.0;
  /// A stop request ends the attempt as the time budget would (status Budget).
  StopToken stop{};
};

enum class LocalStatus { Success, Infeasible, Budget, InvalidProblem };
std::string_view to_string(LocalStatus status) noexcept;

struct LocalResult {
  LocalStatus status = LocalStatus::Infeasible;
  std::string reason;
  /// local_start .. local_goal inclusive.
  std::vector<Vec3> detour;
  /// The validator's verdict on approach_from + detour + depart_to.
  ValidationReport verdict;
  CostBreakdown cost;
  double wall_time_s = 0.0;
  std::size_t iterations = 0;   ///< DE generations or A* expansions
  std::size_t evaluations = 0;  ///< objective evaluations or nodes generated
  std::string stop_reason;
};

class LocalReplanner {
 public:
  virtual ~LocalReplanner() = default;
  virtual std::string_view name() const = 0;
  virtual LocalResult replan(const LocalProblem& problem) = 0;
};

}  // namespace uavplan
