#include "interruption.hpp"

#include <csignal>

#include <atomic>
#include <system_error>

namespace uavplan::cli {

namespace {

// The one piece of global mutable state in the program, and the only thing the signal
// handler touches: a handler may only do async-signal-safe work, and a store to a
// lock-free atomic is that (allocating, printing, removing files or calling
// std::stop_source::request_stop are not). Everything else reads it through StopToken.
std::atomic<int> received_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void record_signal(int signal) {
  int expected = 0;
  received_signal.compare_exchange_strong(expected, signal, std::memory_order_relaxed);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: a second Ctrl-C kills at once (default action) if clean-up hangs.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interrupt_signal() noexcept { return received_signal.load(std::memory_order_relaxed); }

StopToken interrupt_token() noexcept { return StopToken(&received_signal); }

void throw_if_interrupted() {
  if (const int signal = interrupt_signal(); signal != 0) throw Interrupted(signal);
}

OwnedOutputs::OwnedOutputs(std::filesystem::path dir, std::initializer_list<const char*> names) : dir_(std::move(dir)) {
  for (const char* name : names) own(name);
}

OwnedOutputs::~OwnedOutputs() {
  if (keep_) return;
  std::error_code ignored;
  for (const auto& file : files_) std::filesystem::remove(file, ignored);
}

void OwnedOutputs::own(const std::filesystem::path& path) {
  const std::filesystem::path file = path.is_absolute() ? path : dir_ / path;
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  files_.push_back(file);
}

void OwnedOutputs::own(std::span<const char* const> names) {
  for (const char* name : names) own(name);
}

void OwnedOutputs::add(const std::filesystem::path& path) { files_.push_back(path); }

void OwnedOutputs::keep() {
  throw_if_interrupted();
  keep_ = true;
}

std::span<const char* const> run_directory_derived_files() noexcept {
  static constexpr const char* files[] = {"figures/perspective.png",
                                          "figures/top.png",
                                          "figures/profile.png",
                                          "figures/perspective.svg",
                                          "figures/top.svg",
                                          "figures/profile.svg",
                                          "mission.plan",
                                          "mission.waypoints",
                                          "mission.kml",
                                          "mission.geojson",
                                          "mission.csv"};
  return files;
}

}  // namespace uavplan::cli
