#pragma once
// The test's own escape search (issue 35): from a flown state, what the vehicle could still
// do at its bare rate limits (straight on for a while, then a full-rate turn either way,
// level, climbing to just under the ceiling or descending), integrated with kinematics of
// the test's own and judged by the independent judge. Its best is what "unavoidable" must
// be measured against: a flight may break a limit only where no escape of this set keeps
// clear, and then by no more than the least this set leaves.
#include <limits>
#include <string>

#include "independent_judge.hpp"

namespace uavplan::test_support {

struct EscapeState {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double time_s = 0.0;
};

struct EscapeSearchResult {
  /// The least worst excess (m) over the set: <= tolerance means an escape existed.
  double least_worst_m = 0.0;
  /// The least worst excess of those that end clear (their last lap within every limit):
  /// ways out of a zone or a threat the vehicle is in, deeper first perhaps; +inf if none.
  double least_worst_ending_clear_m = std::numeric_limits<double>::infinity();
  std::string best;  ///< which manoeuvre, in words
};

/// Searches the set from `state` against the scenario (events from their appear times).
EscapeSearchResult search_escapes(const Scenario& scenario, const EscapeState& state, const JudgeOptions& options = {});

/// The worst excess of a judge report over the limits an escape is about (zone depth and
/// margin, lateral, clearance, ceiling, bounds).
double worst_excess(const JudgeReport& r);

}  // namespace uavplan::test_support
