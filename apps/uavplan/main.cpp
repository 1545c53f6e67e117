#include <csignal>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "command.hpp"
#include "interruption.hpp"
#include "uavplan/core/input_error.hpp"

namespace {

// Exit codes (README "Exit codes", docs/robustness.md): 0 done (feasible), 1 ran but the
// plan or flight failed, 2 bad input, 3 internal error, 128 + signal when interrupted.
constexpr int exit_bad_input = 2;
constexpr int exit_internal_error = 3;

int interrupted(int signal) {
  std::cerr << "uavplan: interrupted by "
            << (signal == SIGINT    ? "SIGINT"
                : signal == SIGTERM ? "SIGTERM"
                                    : "a signal")
            << "; the command's unfinished output was removed\n";
  return 128 + signal;
}

int internal_error(const std::string& what) {
  std::cerr << "uavplan: internal error: " << what
            << " (this is a bug: please report it with the command line and input files)\n";
  return exit_internal_error;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uavplan: UAV 3D trajectory planning (improved sparse A* + differential evolution)"};
  app.set_version_flag("--version", std::string("uavplan ") + UAVPLAN_VERSION);
  app.require_subcommand(1);
  uavplan::cli::CommandContext context;
  context.arguments = std::span<char* const>(argv, std::size_t(argc));
  // `--help` lists the subcommands in the order of a user's work: read the scenario, plan,
  // fly, test it against many events, judge a trajectory, hand it on, then compare and
  // measure.
  uavplan::cli::add_validate_command(app, context);
  uavplan::cli::add_plan_command(app, context);
  uavplan::cli::add_run_command(app, context);
  uavplan::cli::add_campaign_command(app, context);
  uavplan::cli::add_check_command(app, context);
  uavplan::cli::add_export_command(app, context);
  uavplan::cli::add_map_command(app, context);
  uavplan::cli::add_plot_command(app, context);
  uavplan::cli::add_compare_command(app, context);
  uavplan::cli::add_bench_command(app, context);
  uavplan::cli::add_bench_voxel_command(app, context);
  using uavplan::cli::interrupt_signal;
  try {
    // For the exit-3 test only (docs/robustness.md): no input reaches an internal error
    // on purpose, so the test asks for one.
    if (const char* v = std::getenv("UAVPLAN_TEST_INTERNAL_ERROR"); v != nullptr && std::strcmp(v, "1") == 0) {
      throw std::logic_error("UAVPLAN_TEST_INTERNAL_ERROR=1 is set");
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every real command-line mistake
    // is bad input and exits 2, like a bad file.
    const int code = app.exit(e);
    return code == 0 ? 0 : exit_bad_input;
  } catch (const uavplan::cli::Interrupted& e) {
    return interrupted(e.signal());
  } catch (const uavplan::InputError& e) {
    // A search cut short by a signal can surface as an error (no reference found ...):
    // the signal is the cause.
    if (interrupt_signal() != 0) return interrupted(interrupt_signal());
    std::cerr << "uavplan: error: " << e.what() << '\n';
    return exit_bad_input;
  } catch (const std::filesystem::filesystem_error& e) {
    if (interrupt_signal() != 0) return interrupted(interrupt_signal());
    // An output directory that cannot be created (a file in the way, no permission) is bad
    // input too.
    std::cerr << "uavplan: error: " << e.what() << '\n';
    return exit_bad_input;
  } catch (const std::bad_alloc&) {
    // Every size an input controls is bounded before allocating (docs/robustness.md), so
    // running out of memory means a bound is missing or too loose.
    return internal_error("out of memory");
  } catch (const std::exception& e) {
    if (interrupt_signal() != 0) return interrupted(interrupt_signal());
    return internal_error(e.what());
  } catch (...) { return internal_error("unknown exception"); }
  return context.exit_code;
}
