#pragma once
// A double as text that reads back as the same double, for files and command lines that
// must reproduce a run (a campaign's event written as a scenario, the command to fly it).
#include <charconv>
#include <string>

namespace uavplan {

/// `v` in the fewest digits that read back as `v` (std::to_chars' shortest form).
inline std::string round_trip_number(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

}  // namespace uavplan
