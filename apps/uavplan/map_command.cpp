#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "interruption.hpp"
#include "option_errors.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/mission_export.hpp"
#include "uavplan/geo/geotiff_map_export.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan::cli {

namespace {

struct MapOptions {
  std::string scenario;
  std::string out = "map.tif";
  std::optional<double> resolution_m;
  bool with_events = false;
};

void run_map(const MapOptions& options) {
  // Refused up front: the GeoTIFF cannot replace a directory, and the clean-up below must
  // never remove one.
  if (std::filesystem::is_directory(options.out))
    throw InputError(options.out, "--out", "is a directory; give the GeoTIFF's file name");
  install_interrupt_handlers();
  const Scenario scenario = load_scenario_argument(options.scenario);
  if (const std::string warning = default_origin_warning(scenario); !warning.empty())
    std::cerr << "uavplan: warning: " << warning << '\n';
  // The GeoTIFF is replaced atomically, so until the write ends the file there is an
  // earlier map's; a map that is interrupted or whose write fails removes it (as `export`
  // does its files), so that it never leaves a map that looks like this run's. A scenario
  // that does not load leaves it alone.
  OwnedOutputs owned({}, {});
  owned.add(options.out);
  throw_if_interrupted();
  const auto planning = shared_planning_map(scenario);
  // A copy only when the events are fused into it.
  std::optional<EquivalentDigitalMap> with_events;
  if (options.with_events) {
    with_events.emplace(*planning);
    for (const auto& event : scenario.events) {
      if (event.threat) with_events->add_threat(*event.threat);
      if (event.no_fly_zone) with_events->add_no_fly_zone(*event.no_fly_zone);
    }
  }
  const EquivalentDigitalMap& map = with_events ? *with_events : *planning;
  GeoTiffMapOptions tiff;
  tiff.pixel_size_m = options.resolution_m;
  tiff.stop = interrupt_token();
  const bool written = naming_options({{"pixel_size_m", "--resolution"}, {"path", "--out"}}, [&] {
    return write_geotiff_map(options.out, map, origin_or_default(scenario), tiff);
  });
  if (!written) throw_if_interrupted();
  owned.keep();
  std::cout << options.out << '\n';
}

}  // namespace

void add_map_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<MapOptions>();
  auto* cmd = app.add_subcommand("map",
                                 "write the equivalent digital map as a GeoTIFF (bands: fused height, terrain, threat "
                                 "height, threat probability, no-fly mask)");
  cmd->add_option("SCENARIO", options->scenario, scenario_argument_help);
  cmd->add_option("--out", options->out, "output GeoTIFF (default: map.tif)");
  cmd->add_option("--resolution", options->resolution_m, "pixel size in metres (default: the map's grid)");
  cmd->add_flag("--with-events", options->with_events,
                "fuse the scenario's pop-up threats and no-fly zones in (the map after they appear)");
  cmd->callback([options, &context] {
    run_map(*options);
    context.exit_code = 0;
  });
}

}  // namespace uavplan::cli
