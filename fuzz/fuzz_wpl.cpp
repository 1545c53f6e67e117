// libFuzzer target: the "QGC WPL 110" waypoint reader (parse_wpl). It has no size cap of
// its own; fuzz_input.hpp caps the input at 1 MiB.
#include "fuzz_input.hpp"
#include "uavplan/io/wpl_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uavplan::fuzz::run_reader(data, size, [](std::string_view text) {
    (void)uavplan::parse_wpl(text, "fuzz.waypoints");
  });
}
