#pragma once
#include <filesystem>
#include <iosfwd>
#include <string>

#include "uavplan/core/trajectory.hpp"

namespace uavplan {

/// Trajectory files: CSV with a header whose first three columns are x,y,z (metres, local
/// frame), one waypoint a row; further columns (t, yaw, pitch, ...) are carried along as
/// extra columns, each with a name of its own (an empty or repeated name is refused).
/// Accepts LF or CRLF and a missing final newline.
/// Throws InputError naming the file, the line/column and the reason.
Trajectory read_trajectory_csv(const std::filesystem::path& path);
Trajectory parse_trajectory_csv(std::istream& in, const std::string& source_name);

/// Written atomically, full double precision (round-trips exactly).
void write_trajectory_csv(const std::filesystem::path& path, const Trajectory& trajectory);
void format_trajectory_csv(std::ostream& out, const Trajectory& trajectory);

}  // namespace uavplan
