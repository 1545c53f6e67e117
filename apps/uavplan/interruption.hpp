#pragma once
// SIGINT / SIGTERM for the command line (docs/robustness.md, "Interruption and exit
// codes"): the handler only records the signal; long work polls it through a StopToken
// and ends early; the command then throws Interrupted, OwnedOutputs removes the files the
// command owns, and main exits 128 + signal with one line on stderr.
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/stop_token.hpp"

namespace uavplan::cli {

/// Installs the SIGINT and SIGTERM handlers (once, from main, before any work).
void install_interrupt_handlers();

/// 0, or the number of the first SIGINT/SIGTERM received.
int interrupt_signal() noexcept;

/// The token every long library call of a command gets.
StopToken interrupt_token() noexcept;

/// A command was stopped by a signal; main turns it into exit 128 + signal.
class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal) noexcept : signal_(signal) {}
  int signal() const noexcept { return signal_; }
  const char* what() const noexcept override { return "interrupted"; }

 private:
  int signal_;
};

/// Throws Interrupted when a signal has arrived.
void throw_if_interrupted();

/// The files a command owns in its output directory. The constructor removes them (a
/// directory never holds files of an earlier run beside this one's); unless keep() is
/// called, the destructor removes them again, together with every file add()ed (so an
/// interrupted or failed command leaves none of its files rather than some of them).
class OwnedOutputs {
 public:
  OwnedOutputs(std::filesystem::path dir, std::initializer_list<const char*> names);
  OwnedOutputs(const OwnedOutputs&) = delete;
  OwnedOutputs& operator=(const OwnedOutputs&) = delete;
  ~OwnedOutputs();

  /// Owns one more file (removes it now if present; DIR-relative or absolute).
  void own(const std::filesystem::path& path);
  void own(std::span<const char* const> names);
  /// Owns a file just written (not removed now).
  void add(const std::filesystem::path& path);
  /// Throws Interrupted if a signal arrived, else keeps the files from now on.
  void keep();

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
  bool keep_ = false;
};

/// The derived files of a run directory (figures, mission exports): owned by `plan` and
/// `run`, since they would describe an earlier run.
std::span<const char* const> run_directory_derived_files() noexcept;

}  // namespace uavplan::cli
