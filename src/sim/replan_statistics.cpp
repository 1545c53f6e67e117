#include "uavplan/sim/replan_statistics.hpp"

#include <algorithm>

namespace uavplan {

ReplanStatistics replan_statistics(const SimulationResult& result) {
  ReplanStatistics s;
  double sum = 0.0;
  for (const ReplanRecord& r : result.replans) {
    ++s.events;
    r.accepted ? ++s.accepted : ++s.failed;
    s.calls += r.attempts.size();
    sum += r.latency_s;
    s.latency_max_s = std::max(s.latency_max_s, r.latency_s);
    s.iterations_total += r.iterations;
    if (r.late) ++s.late;
    for (const auto& a : r.attempts) {
      s.call_latency_max_s = std::max(s.call_latency_max_s, a.latency_s);
      if (a.global && a.accepted) ++s.global_fallbacks;
    }
  }
  s.decision_max_s = result.slowest_decision_s();
  s.latency_mean_s = s.events > 0 ? sum / double(s.events) : 0.0;
  return s;
}

}  // namespace uavplan
