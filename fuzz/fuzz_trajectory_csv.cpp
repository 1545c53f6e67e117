// libFuzzer target: the trajectory CSV reader (parse_trajectory_csv). It has no size cap
// of its own; fuzz_input.hpp caps the input at 1 MiB.
// Oracles, for every accepted input: every value finite, one row of extra values per
// point; format_trajectory_csv's text reads back to the same columns and the same values
// bit for bit (the writer's documented precision: %.17g, "round-trips exactly").
#include <sstream>
#include <string>

#include "oracles.hpp"
#include "uavplan/formats/trajectory_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavplan::fuzz;
  const auto t = accepted(data, size, [](std::string_view text) {
    std::istringstream in{std::string(text)};
    return uavplan::parse_trajectory_csv(in, "fuzz.csv");
  });
  if (!t) return 0;
  UAVPLAN_ORACLE("csv: waypoints", !t->points.empty());
  UAVPLAN_ORACLE("csv: extra shape", t->extra_values.size() == t->points.size() * t->extra_columns.size());
  for (const auto& p : t->points) UAVPLAN_ORACLE("csv: finite point", p.allFinite());
  for (const double v : t->extra_values) UAVPLAN_ORACLE("csv: finite extra value", std::isfinite(v));

  std::ostringstream out;
  uavplan::format_trajectory_csv(out, *t);
  const auto u = reread("csv round trip", [&out] {
    std::istringstream in{out.str()};
    return uavplan::parse_trajectory_csv(in, "fuzz-written.csv");
  });
  UAVPLAN_ORACLE("csv round trip: points", u.points.size() == t->points.size());
  UAVPLAN_ORACLE("csv round trip: extra columns", u.extra_columns == t->extra_columns);
  UAVPLAN_ORACLE("csv round trip: extra values", u.extra_values.size() == t->extra_values.size());
  for (std::size_t i = 0; i < t->points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      UAVPLAN_ORACLE("csv round trip: point bits", same_bits(u.points[i][k], t->points[i][k]));
  for (std::size_t i = 0; i < t->extra_values.size(); ++i)
    UAVPLAN_ORACLE("csv round trip: extra bits", same_bits(u.extra_values[i], t->extra_values[i]));
  return 0;
}
