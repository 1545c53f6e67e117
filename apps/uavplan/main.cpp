#include <exception>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "uavplan/core/input_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"uavplan: UAV 3D trajectory planning (improved sparse A* + differential evolution)"};
  app.set_version_flag("--version", std::string("uavplan ") + UAVPLAN_VERSION);
  app.require_subcommand(1);
  uavplan::cli::CommandContext context;
  uavplan::cli::add_validate_command(app, context);
  uavplan::cli::add_check_command(app, context);
  uavplan::cli::add_export_command(app, context);
  uavplan::cli::add_map_command(app, context);
  uavplan::cli::add_run_command(app, context);
  uavplan::cli::add_compare_command(app, context);
  uavplan::cli::add_plot_command(app, context);
  uavplan::cli::add_bench_voxel_command(app, context);
  uavplan::cli::add_plan_command(app, context);
  uavplan::cli::add_campaign_command(app, context);
  uavplan::cli::add_bench_command(app, context);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every real command-line mistake
    // is bad input and exits 2, like a bad file.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const uavplan::InputError& e) {
    std::cerr << "uavplan: error: " << e.what() << '\n';
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // An output directory that cannot be created (a file in the way, no permission) is bad
    // input too.
    std::cerr << "uavplan: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavplan: error: " << e.what() << '\n';
    return 3;
  }
  return context.exit_code;
}
