// libFuzzer target: the QGroundControl .plan reader (parse_qgc_plan). It has no size cap
// of its own; fuzz_input.hpp caps the input at 1 MiB.
#include "fuzz_input.hpp"
#include "uavplan/io/qgc_plan_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uavplan::fuzz::run_reader(data, size, [](std::string_view text) {
    (void)uavplan::parse_qgc_plan(text, "fuzz.plan");
  });
}
