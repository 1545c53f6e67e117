// libFuzzer target: the airspace reader (read_airspace_text), GeoJSON and KML. Each input
// is read in both formats: the wrong one fails at the first character, so one corpus
// serves both. The reader caps its input at 64 MiB itself.
#include "fuzz_input.hpp"
#include "uavplan/io/airspace_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using uavplan::AirspaceFormat;
  for (const AirspaceFormat format : {AirspaceFormat::GeoJson, AirspaceFormat::Kml}) {
    uavplan::fuzz::run_reader(data, size, [format](std::string_view text) {
      (void)uavplan::read_airspace_text(text, format, "fuzz.airspace");
    });
  }
  return 0;
}
