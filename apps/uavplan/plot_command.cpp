// `uavplan plot DIR`: re-draw the figures of a finished run (or plan) directory.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "interruption.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/core/test_hooks.hpp"
#include "uavplan/plot/run_directory_plot.hpp"

namespace uavplan::cli {

namespace {

struct PlotOptions {
  std::string directory;
  std::string format = "png";
  int width_px = 1200;
  int height_px = 800;
};

std::vector<plot::FigureFormat> formats_from(const std::string& name) {
  if (const auto one = plot::figure_format_named(name)) return {*one};
  if (name == "both") return {plot::FigureFormat::Png, plot::FigureFormat::Svg};
  throw InputError("", "--format", "must be png, svg or both, not '" + name + "'");
}

void run_plot(const PlotOptions& options) {
  const auto formats = formats_from(options.format);
  if (options.width_px < 200 || options.height_px < 150 || options.width_px > 8000 || options.height_px > 8000) {
    throw InputError("", "--width/--height", "width must be 200..8000 and height 150..8000 pixels");
  }
  install_interrupt_handlers();
  const plot::RunDirectoryContents contents = plot::load_run_directory(options.directory);
  // The figures asked for are replaced one by one, atomically; a plot that does not
  // finish removes all of them (as `export` does its files), so that the directory never
  // shows some figures of this drawing beside others of an earlier one.
  const std::filesystem::path figures = std::filesystem::path(options.directory) / "figures";
  using Render =
      void (*)(const EquivalentDigitalMap&, const plot::RunPlotData&, const std::filesystem::path&, plot::FigureSize);
  const struct {
    const char* name;
    Render render;
  } views[] = {{"perspective.", plot::render_perspective_view},
               {"top.", plot::render_top_view},
               {"profile.", plot::render_altitude_profile}};
  OwnedOutputs owned(figures, {});
  for (const plot::FigureFormat format : formats)
    for (const auto& view : views) owned.add(figures / (view.name + std::string(plot::figure_extension(format))));
  std::filesystem::create_directories(figures);
  std::vector<std::filesystem::path> written;
  for (const plot::FigureFormat format : formats) {
    for (const auto& view : views) {
      // A figure takes up to seconds; the signal is looked at between them.
      if (!written.empty()) test_hooks::under_way(test_hooks::Phase::Figures, interrupt_token());
      throw_if_interrupted();
      written.push_back(figures / (view.name + std::string(plot::figure_extension(format))));
      view.render(*contents.map, contents.data, written.back(), {options.width_px, options.height_px});
    }
  }
  owned.keep();
  for (const auto& path : written) std::cout << path.string() << '\n';
}

}  // namespace

void add_plot_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot",
                                 "draw a run or plan directory's figures into DIR/figures/: perspective (3D view), "
                                 "top (contours), profile (altitude along the path)");
  cmd->add_option("DIR", options->directory, "run or plan output directory")->required();
  cmd->add_option("--format", options->format, "png (default), svg or both");
  cmd->add_option("--width", options->width_px, "figure width in pixels (default 1200)");
  cmd->add_option("--height", options->height_px, "figure height in pixels (default 800)");
  cmd->callback([options, &context] {
    run_plot(*options);
    context.exit_code = 0;
  });
}

}  // namespace uavplan::cli

// Cairo's text rendering leaves fontconfig's process-wide caches allocated at exit; with
// UAVPLAN_SANITIZE, LeakSanitizer would report them for every command that drew a figure
// (plot, run --plot, compare --plot). Not our memory: suppressed by library name.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
// And without the table of suppressions used at exit, which would otherwise be the only
// text on stderr of a successful command that drew a figure.
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
