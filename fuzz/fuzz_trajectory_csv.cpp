// libFuzzer target: the trajectory CSV reader (parse_trajectory_csv). It has no size cap
// of its own; fuzz_input.hpp caps the input at 1 MiB.
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "uavplan/io/trajectory_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uavplan::fuzz::run_reader(data, size, [](std::string_view text) {
    std::istringstream in{std::string(text)};
    (void)uavplan::parse_trajectory_csv(in, "fuzz.csv");
  });
}
