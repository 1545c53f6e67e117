#include "uavplan/formats/trajectory_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

double parse_number(std::string_view cell, const std::string& source, const std::string& where) {
  double value = 0.0;
  const auto* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, value);
  if (cell.empty() || ec != std::errc() || ptr != end) {
    throw InputError(source, where, "not a number: '" + std::string(cell) + "'");
  }
  if (!std::isfinite(value)) throw InputError(source, where, "value is not finite");
  return value;
}

// A column without a name, or with another's, would be read back as the wrong quantity by
// whoever looks columns up by name (the plots, a user's script), so both are refused.
void check_column_names(const std::vector<std::string>& header, const std::string& source) {
  for (std::size_t k = 3; k < header.size(); ++k) {
    const std::string where = "header, column " + std::to_string(k + 1);
    if (header[k].empty()) throw InputError(source, where, "the column has no name");
    for (std::size_t j = 0; j < k; ++j) {
      if (header[j] == header[k])
        throw InputError(source, where, "'" + header[k] + "' repeats column " + std::to_string(j + 1));
    }
  }
}

}  // namespace

Trajectory parse_trajectory_csv(std::istream& in, const std::string& source) {
  std::string line;
  std::size_t line_no = 0;
  Trajectory traj;
  // Header: first non-empty line.
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw InputError(source, "header", "file is empty (expected a header x,y,z,...)");
  // Copied: the views from split() point into `line`, which the row loop overwrites.
  const auto header_views = split(line);
  const std::vector<std::string> header(header_views.begin(), header_views.end());
  if (header.size() < 3 || header[0] != "x" || header[1] != "y" || header[2] != "z") {
    throw InputError(source, "header", "the first three columns must be x,y,z");
  }
  check_column_names(header, source);
  for (std::size_t k = 3; k < header.size(); ++k) traj.extra_columns.emplace_back(header[k]);
  const std::size_t columns = header.size();
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto cells = split(line);
    const std::string where = "line " + std::to_string(line_no);
    if (cells.size() != columns) {
      throw InputError(source, where,
                       "expected " + std::to_string(columns) + " columns, found " + std::to_string(cells.size()));
    }
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = parse_number(cells[k], source, where + ", column " + header[k]);
    traj.points.push_back(p);
    for (std::size_t k = 3; k < columns; ++k) {
      traj.extra_values.push_back(parse_number(cells[k], source, where + ", column " + header[k]));
    }
  }
  if (traj.points.empty()) throw InputError(source, "rows", "no waypoints after the header");
  return traj;
}

Trajectory read_trajectory_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open trajectory file");
  return parse_trajectory_csv(in, path.string());
}

void format_trajectory_csv(std::ostream& out, const Trajectory& traj) {
  out << "x,y,z";
  for (const auto& name : traj.extra_columns) out << ',' << name;
  out << '\n';
  // %.17g (round-trips every double), by to_chars: the stream's own formatting took most
  // of the time of writing a run directory.
  std::string line;
  auto append = [&line](double v) {
    char digits[32];
    const auto end = std::to_chars(digits, digits + sizeof digits, v, std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10)
                         .ptr;
    line.append(digits, end);
  };
  const std::size_t extra = traj.extra_columns.size();
  for (std::size_t i = 0; i < traj.points.size(); ++i) {
    const Vec3& p = traj.points[i];
    line.clear();
    append(p.x()), line += ',', append(p.y()), line += ',', append(p.z());
    for (std::size_t k = 0; k < extra; ++k) line += ',', append(traj.extra_values[i * extra + k]);
    line += '\n';
    out << line;
  }
}

void write_trajectory_csv(const std::filesystem::path& path, const Trajectory& traj) {
  write_file_atomically(path, [&traj](std::ostream& out) { format_trajectory_csv(out, traj); });
}

}  // namespace uavplan
