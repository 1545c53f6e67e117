// Built against an installed uavplan: checks that headers, library and dependencies are
// all found through the package config, and runs the README's library example (on the
// built-in city instead of its file) to check it still compiles and plans. It then reads a
// KML zone, which makes the installed library open GDAL on first use (the consumer does
// not link GDAL; src/geo/gdal_library.hpp).
#include <cstdio>

#include <uavplan/uavplan.hpp>

#include "uavplan/geo/airspace_file.hpp"

int main() {
  const auto mission = uavplan::Mission::builtin("paper-urban");
  const uavplan::PlanResult result = mission.plan();  // improved sparse A*; a PlanRequest picks another
  if (!result.feasible()) {
    std::printf("consumer: plan not feasible: %s\n", result.reason.c_str());
    return 1;
  }
  const auto zones = uavplan::read_airspace_text(
      "<kml><Placemark><Polygon><outerBoundaryIs><LinearRing><coordinates>"
      "10.0,0.0 10.1,0.0 10.1,0.1 10.0,0.0</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></kml>",
      uavplan::AirspaceFormat::Kml, "consumer.kml");
  if (zones.size() != 1 || zones[0].ring_lat_lon_deg.size() != 3) {
    std::printf("consumer: the KML zone was not read back\n");
    return 1;
  }
  const uavplan::MissionRun run = mission.fly(result, {});
  if (!run.flight || !run.flight->flown_verdict.validated) {
    std::printf("consumer: the flight was not flown and judged\n");
    return 1;
  }
  std::printf(
      "consumer: find_package(uavplan) works; planned %.2f km, J %.1f, feasible; read a KML zone through GDAL\n",
      result.cost.length_m / 1000.0, result.cost.total);
  return 0;
}
