// Built against an installed uavplan: checks that the facade's headers, the libraries and
// their dependencies are all found through the package config (only the facade and what
// it reaches are installed), and runs the README's library example (on the built-in city
// instead of its file) to check it still compiles, plans and flies. It then loads a
// scenario with a KML airspace file, which makes the installed library open GDAL on first
// use (the consumer does not link GDAL; src/geo/gdal_library.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <uavplan/uavplan.hpp>

namespace {

constexpr const char* kml =
    "<kml><Placemark><Polygon><outerBoundaryIs><LinearRing><coordinates>"
    "10.005,0.005 10.015,0.005 10.015,0.015 10.005,0.005</coordinates></LinearRing></outerBoundaryIs>"
    "</Polygon></Placemark></kml>\n";

constexpr const char* scenario = R"(format_version: 1
name: consumer-kml
geo_origin: {latitude_deg: 0.0, longitude_deg: 10.0, altitude_m: 0}
map:
  bounds: {x_min_m: 0, x_max_m: 3000, y_min_m: 0, y_max_m: 3000}
  resolution_m: 50
  horizontal_unit_m: 100
  airspace:
    - file: consumer-zone.kml
vehicle: {speed_mps: 20, min_leg_length_m: 200, min_clearance_m: 40, max_range_factor: 2}
start: {x_m: 200, y_m: 2800, z_m: 100}
goal: {x_m: 2800, y_m: 2800, z_m: 100}
)";

}  // namespace

int main() {
  const auto mission = uavplan::Mission::builtin("paper-urban");
  const uavplan::PlanResult result = mission.plan();  // improved sparse A*; a PlanRequest picks another
  if (!result.feasible()) {
    std::printf("consumer: plan not feasible: %s\n", result.reason.c_str());
    return 1;
  }
  const uavplan::MissionRun run = mission.fly(result, {});
  if (!run.flight || !run.flight->flown_verdict.validated) {
    std::printf("consumer: the flight was not flown and judged\n");
    return 1;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "uavplan-consumer";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "consumer-zone.kml") << kml;
  const auto with_zone = uavplan::Mission::from_text(scenario, "consumer.yaml", dir);
  if (with_zone.scenario().map.no_fly_zones.size() != 1) {
    std::printf("consumer: the KML zone was not read\n");
    return 1;
  }
  std::printf(
      "consumer: find_package(uavplan) works; planned %.2f km, J %.1f, feasible; read a KML zone through GDAL\n",
      result.cost.length_m / 1000.0, result.cost.total);
  return 0;
}
