// libFuzzer target: the Moving AI 2D readers, parse_grid_map_2d (.map) and
// parse_grid_scenarios_2d (.scen). Each input is read as both: the wrong one fails on the
// first line, so one corpus serves both. fuzz_input.hpp caps the input at 1 MiB.
#include "fuzz_input.hpp"
#include "uavplan/io/moving_ai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  uavplan::fuzz::run_reader(data, size, [](std::string_view t) {
    (void)uavplan::parse_grid_map_2d(t, "fuzz.map");
  });
  uavplan::fuzz::run_reader(data, size, [](std::string_view t) {
    (void)uavplan::parse_grid_scenarios_2d(t, "fuzz.scen");
  });
  return 0;
}
