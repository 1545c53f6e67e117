#pragma once
// Runs the built `uavplan` program (path in UAVPLAN_CLI) as a user would, for the
// end-to-end tests: the command line goes through the shell, stdout and stderr together.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace uavplan::cli_test {

struct CliRun {
  int exit_code = -1;  ///< -1 when the program did not exit normally (a crash)
  std::string output;  ///< stdout and stderr together
};

/// Single-quotes an argument for the shell.
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline CliRun run(const std::string& arguments) {
  const std::string command = quoted(UAVPLAN_CLI) + " " + arguments + " 2>&1";
  CliRun result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace uavplan::cli_test
