#include "uavplan/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  // Unique per process and call so concurrent writers never share a temporary.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return tmp;
}

/// Test-only (tests/cli/interrupt_cli_test.cpp): UAVPLAN_TEST_SIGNAL_AT_WRITE=N raises
/// SIGINT (N:TERM, SIGTERM) in the N-th file this process writes, after its last byte and
/// before the rename, the worst place for a signal, so a test can interrupt every write
/// point of a command without racing the clock. Unset, it costs one static read.
void signal_if_asked_at_this_write() {
  struct Asked {
    long write = 0;
    int signal = SIGINT;
  };
  static const Asked asked = [] {
    Asked a;
    const char* v = std::getenv("UAVPLAN_TEST_SIGNAL_AT_WRITE");
    if (v == nullptr) return a;
    char* end = nullptr;
    a.write = std::strtol(v, &end, 10);
    if (end != nullptr && std::strcmp(end, ":TERM") == 0) a.signal = SIGTERM;
    return a;
  }();
  static std::atomic<long> writes{0};
  if (asked.write > 0 && writes.fetch_add(1) + 1 == asked.write) std::raise(asked.signal);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = temporary_beside(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw std::runtime_error("write failed");
    }
    signal_if_asked_at_this_write();
    std::filesystem::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    // An output that cannot be written is the user's input (the --out path) going wrong:
    // InputError, so the program says so in one line and exits 2.
    throw InputError(path.string(), "", std::string("cannot write the file: ") + e.what());
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(
      path, [content](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace uavplan
