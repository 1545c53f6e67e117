// libFuzzer target: the YAML scenario loader (load_scenario_text), which also builds the
// map of every scenario it accepts and checks start and goal against it. The loader caps
// its input at 64 MiB itself; fuzz_input.hpp caps it at 1 MiB.
//
// The map is capped at 2^18 nodes (ScenarioLimits), not the library's 2 x 10^7: a valid
// 1.55 M-node map loads in 0.4 s in Release but took 16.5 s under this build's ASan, UBSan
// and coverage, past the fuzzer's 10 s limit, and building a large map exercises no
// reader code a small one does not. The refusal itself stays fuzzed, through the same
// branch as the library's bound; maps from 2^18 nodes to that bound are not built here.
//
// Relative file names (elevation rasters, airspace files) resolve against an empty
// directory, so that the fuzzer exercises the loader rather than GDAL on the shipped data.
#include <filesystem>
#include <system_error>

#include "fuzz_input.hpp"
#include "uavplan/io/scenario_loader.hpp"

namespace {

const std::filesystem::path& empty_base_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / "uavplan-fuzz-empty";
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& base = empty_base_dir();
  static constexpr uavplan::ScenarioLimits limits{.max_grid_nodes = 262144.0};
  return uavplan::fuzz::run_reader(data, size, [&base](std::string_view text) {
    (void)uavplan::load_scenario_text(text, "fuzz.yaml", base, limits);
  });
}
