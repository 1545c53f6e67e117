// libFuzzer target: the YAML scenario loader (load_scenario_text), which also builds the
// map of every scenario it accepts and checks start and goal against it. The loader caps
// its input at 64 MiB and the map at EquivalentDigitalMap::max_grid_nodes itself;
// fuzz_input.hpp caps the input at 1 MiB.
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
  return uavplan::fuzz::run_reader(data, size, [&base](std::string_view text) {
    (void)uavplan::load_scenario_text(text, "fuzz.yaml", base);
  });
}
