#include "uavplan/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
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

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = temporary_beside(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw std::runtime_error("write failed");
    }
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
  write_file_atomically(path, [content](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

}  // namespace uavplan
