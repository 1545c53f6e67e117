#pragma once
// Runs the built `uavplan` program (path in UAVPLAN_CLI) as a user would, for the
// end-to-end tests: the command line goes through the shell; stdout and stderr are
// captured apart (stderr through a temporary file), so a test can tell which one a
// message went to.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace uavplan::cli_test {

struct CliRun {
  int exit_code = -1;  ///< -1 when the program did not exit normally (a crash)
  std::string out;     ///< what the program wrote to stdout
  std::string err;     ///< what the program wrote to stderr
  std::string output;  ///< stdout then stderr, for tests that look for a text in either
};

/// Single-quotes an argument for the shell.
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline CliRun run(const std::string& arguments) {
  CliRun result;
  std::string err_path = "/tmp/uavplan-cli-stderr-XXXXXX";
  const int fd = ::mkstemp(err_path.data());
  if (fd < 0) return result;
  ::close(fd);
  const std::string command = cli_test::quoted(UAVPLAN_CLI) + " " + arguments + " 2>" + cli_test::quoted(err_path);
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe != nullptr) {
    std::array<char, 4096> buffer{};
    std::size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.out.append(buffer.data(), n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err_path, std::ios::binary);
    std::ostringstream err;
    err << in.rdbuf();
    result.err = err.str();
  }
  std::remove(err_path.c_str());
  result.output = result.out + result.err;
  return result;
}

/// The whole content of a file (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A per-process path in the temporary directory, removed if an earlier run left it.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("uavplan-cli-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace uavplan::cli_test
