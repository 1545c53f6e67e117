#include "uavplan/formats/moving_ai.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

/// Splits text into lines (LF or CRLF) and tokens, and raises errors that name the line.
class LineReader {
 public:
  LineReader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  /// The next line without its terminator; false at the end. A final newline does not
  /// start an extra empty line.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) {
      ++line_no_;  // errors about a missing line name the line that should be there
      return false;
    }
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_no_;
    return true;
  }
  /// True when only blank lines remain.
  bool rest_blank() const { return text_.find_first_not_of(" \t\r\n", pos_) == std::string_view::npos; }

  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(source_, "line " + std::to_string(line_no_), reason);
  }
  std::size_t line_no() const noexcept { return line_no_; }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
};

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::int32_t parse_int(const LineReader& r, std::string_view tok, const char* what) {
  std::int32_t v = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc{} || end != tok.data() + tok.size()) {
    r.fail(std::string(what) + ": '" + std::string(tok) + "' is not an integer");
  }
  return v;
}

std::int32_t parse_nonnegative(const LineReader& r, std::string_view tok, const char* what) {
  const std::int32_t v = parse_int(r, tok, what);
  if (v < 0) r.fail(std::string(what) + ": " + std::to_string(v) + " is negative");
  return v;
}

double parse_length(const LineReader& r, std::string_view tok, const char* what) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc{} || end != tok.data() + tok.size() || !std::isfinite(v)) {
    r.fail(std::string(what) + ": '" + std::string(tok) + "' is not a finite number");
  }
  if (v < 0.0) r.fail(std::string(what) + ": " + std::string(tok) + " is negative");
  return v;
}

/// Every data line of a benchmark file must carry content; a blank line is only allowed
/// at the end of the file.
bool next_data_line(LineReader& r, std::string_view& line) {
  if (!r.next(line)) return false;
  if (tokens(line).empty()) {
    if (r.rest_blank()) return false;
    r.fail("empty line");
  }
  return true;
}

void read_version_line(LineReader& r) {
  std::string_view line;
  if (!r.next(line)) r.fail("empty file: expected 'version 1'");
  const auto tok = tokens(line);
  if (tok.size() != 2 || tok[0] != "version") { r.fail("expected 'version 1', found '" + std::string(line) + "'"); }
  double version = 0.0;
  const auto [end, ec] = std::from_chars(tok[1].data(), tok[1].data() + tok[1].size(), version);
  if (ec != std::errc{} || end != tok[1].data() + tok[1].size() || version != 1.0) {
    r.fail("unsupported version '" + std::string(tok[1]) + "' (expected 1)");
  }
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open file");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "read error");
  return std::move(buf).str();
}

}  // namespace

VoxelMap parse_voxel_map(std::string_view text, const std::string& source) {
  LineReader r(text, source);
  std::string_view line;
  if (!r.next(line)) r.fail("empty file: expected 'voxel X Y Z'");
  const auto head = tokens(line);
  if (head.size() != 4 || head[0] != "voxel") { r.fail("expected 'voxel X Y Z', found '" + std::string(line) + "'"); }
  const std::int32_t nx = parse_int(r, head[1], "size X");
  const std::int32_t ny = parse_int(r, head[2], "size Y");
  const std::int32_t nz = parse_int(r, head[3], "size Z");
  if (nx <= 0 || ny <= 0 || nz <= 0) r.fail("map sizes must be positive");
  if (double(nx) * double(ny) * double(nz) > double(VoxelMap::max_voxels)) {
    r.fail("map of " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) +
           " voxels is too large");
  }
  VoxelMap map(nx, ny, nz);
  while (next_data_line(r, line)) {
    const auto tok = tokens(line);
    if (tok.size() != 3) { r.fail("expected 'x y z', found " + std::to_string(tok.size()) + " fields"); }
    const std::int32_t x = parse_int(r, tok[0], "x");
    const std::int32_t y = parse_int(r, tok[1], "y");
    const std::int32_t z = parse_int(r, tok[2], "z");
    if (!map.in_bounds(x, y, z)) {
      r.fail("voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ") is outside the " +
             std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) + " map");
    }
    map.set_blocked(x, y, z);
  }
  return map;
}

VoxelMap read_voxel_map(const std::filesystem::path& path) { return parse_voxel_map(read_text(path), path.string()); }

VoxelScenarioFile parse_voxel_scenarios(std::string_view text, const std::string& source) {
  LineReader r(text, source);
  read_version_line(r);
  VoxelScenarioFile out;
  std::string_view line;
  if (!r.next(line)) r.fail("missing map file name");
  const auto name = tokens(line);
  if (name.size() != 1) r.fail("expected the map file name, found '" + std::string(line) + "'");
  out.map_name = std::string(name[0]);
  while (next_data_line(r, line)) {
    const auto tok = tokens(line);
    if (tok.size() != 8) {
      r.fail("expected 8 fields 'sx sy sz gx gy gz optimal_length heuristic_ratio', found " +
             std::to_string(tok.size()));
    }
    VoxelBenchmarkProblem p;
    p.start = {parse_nonnegative(r, tok[0], "sx"), parse_nonnegative(r, tok[1], "sy"),
               parse_nonnegative(r, tok[2], "sz")};
    p.goal = {parse_nonnegative(r, tok[3], "gx"), parse_nonnegative(r, tok[4], "gy"),
              parse_nonnegative(r, tok[5], "gz")};
    p.optimal_length = parse_length(r, tok[6], "optimal_length");
    p.heuristic_ratio = parse_length(r, tok[7], "heuristic_ratio");
    p.line = r.line_no();
    out.problems.push_back(p);
  }
  return out;
}

VoxelScenarioFile read_voxel_scenarios(const std::filesystem::path& path) {
  return parse_voxel_scenarios(read_text(path), path.string());
}

void check_problems_fit_map(const VoxelScenarioFile& scenarios, const VoxelMap& map, const std::string& source) {
  const auto describe = [](const LatticeCell& c) {
    return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " + std::to_string(c.z) + ")";
  };
  for (const VoxelBenchmarkProblem& p : scenarios.problems) {
    for (const LatticeCell* c : {&p.start, &p.goal}) {
      const char* which = c == &p.start ? "start " : "goal ";
      if (!map.in_bounds(c->x, c->y, c->z)) {
        throw InputError(source, "line " + std::to_string(p.line), which + describe(*c) + " is outside the map");
      }
      if (map.blocked(c->x, c->y, c->z)) {
        throw InputError(source, "line " + std::to_string(p.line), which + describe(*c) + " is a blocked voxel");
      }
    }
  }
}

VoxelMap parse_grid_map_2d(std::string_view text, const std::string& source) {
  LineReader r(text, source);
  std::string_view line;
  const auto expect_header = [&](std::string_view key) -> std::int32_t {
    if (!r.next(line)) r.fail("missing header line '" + std::string(key) + "'");
    const auto tok = tokens(line);
    if (tok.size() != 2 || tok[0] != key) {
      r.fail("expected '" + std::string(key) + " ...', found '" + std::string(line) + "'");
    }
    if (key == "type") {
      if (tok[1] != "octile") r.fail("unsupported map type '" + std::string(tok[1]) + "'");
      return 0;
    }
    const std::int32_t v = parse_int(r, tok[1], std::string(key).c_str());
    if (v <= 0) r.fail(std::string(key) + " must be positive");
    return v;
  };
  expect_header("type");
  const std::int32_t height = expect_header("height");
  const std::int32_t width = expect_header("width");
  if (!r.next(line) || tokens(line).size() != 1 || tokens(line)[0] != "map") { r.fail("expected 'map'"); }
  if (double(width) * double(height) > double(VoxelMap::max_voxels)) r.fail("map too large");
  // Two passes over the rows: the first checks them all, the second fills the map, so that
  // a 44-byte header declaring 46,000 x 46,000 cells is refused by its missing rows before
  // 2 GiB are allocated (libFuzzer's out-of-memory report; docs/robustness.md, Fuzzing).
  const LineReader rows = r;
  const auto scan = [&](LineReader& reader, VoxelMap* map) {
    for (std::int32_t y = 0; y < height; ++y) {
      if (!reader.next(line)) {
        reader.fail("map ends after " + std::to_string(y) + " of " + std::to_string(height) + " rows");
      }
      if (std::int32_t(line.size()) != width) {
        reader.fail("row has " + std::to_string(line.size()) + " characters, expected " + std::to_string(width));
      }
      for (std::int32_t x = 0; x < width; ++x) {
        switch (line[std::size_t(x)]) {
          case '.':
          case 'G':
          case 'S': break;
          case '@':
          case 'O':
          case 'T':
          case 'W':
            if (map) map->set_blocked(x, y, 0);
            break;
          default:
            reader.fail("unknown terrain character '" + std::string(1, line[std::size_t(x)]) + "' at column " +
                        std::to_string(x));
        }
      }
    }
  };
  scan(r, nullptr);
  VoxelMap map(width, height, 1);
  LineReader fill = rows;
  scan(fill, &map);
  if (!r.rest_blank()) {
    r.next(line);
    r.fail("text after the last map row");
  }
  return map;
}

VoxelMap read_grid_map_2d(const std::filesystem::path& path) {
  return parse_grid_map_2d(read_text(path), path.string());
}

std::vector<GridBenchmarkProblem> parse_grid_scenarios_2d(std::string_view text, const std::string& source) {
  LineReader r(text, source);
  read_version_line(r);
  std::vector<GridBenchmarkProblem> out;
  std::string_view line;
  while (next_data_line(r, line)) {
    const auto tok = tokens(line);
    if (tok.size() != 9) {
      r.fail("expected 9 fields 'bucket map width height sx sy gx gy optimal', found " + std::to_string(tok.size()));
    }
    GridBenchmarkProblem p;
    p.bucket = parse_nonnegative(r, tok[0], "bucket");
    p.map_path = std::string(tok[1]);
    p.map_width = parse_nonnegative(r, tok[2], "map_width");
    p.map_height = parse_nonnegative(r, tok[3], "map_height");
    p.start = {parse_nonnegative(r, tok[4], "start_x"), parse_nonnegative(r, tok[5], "start_y"), 0};
    p.goal = {parse_nonnegative(r, tok[6], "goal_x"), parse_nonnegative(r, tok[7], "goal_y"), 0};
    p.optimal_length = parse_length(r, tok[8], "optimal_length");
    p.line = r.line_no();
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<GridBenchmarkProblem> read_grid_scenarios_2d(const std::filesystem::path& path) {
  return parse_grid_scenarios_2d(read_text(path), path.string());
}

}  // namespace uavplan
