// `uavplan bench peers` in a build with the peers: runs uavplan-peers, the same commands
// linked with OMPL and pagmo2, in this process's place, so that uavplan itself never maps
// those libraries (apps/uavplan/CMakeLists.txt says why).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>
#include <vector>

#include "bench_peers.hpp"

namespace uavplan::cli {

int run_bench_peers(PeersArgs, std::span<char* const> command_line) {
  // Beside this program, wherever it was started from (build tree or install prefix).
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path twin = self.parent_path() / UAVPLAN_PEERS_PROGRAM;
  if (error) {
    std::cerr << "uavplan: error: `bench peers` cannot find " << UAVPLAN_PEERS_PROGRAM
              << ": /proc/self/exe: " << error.message() << '\n';
    return 2;
  }
  const std::string path = twin.string();
  std::vector<char*> argv(command_line.begin(), command_line.end());
  if (argv.empty()) argv.push_back(nullptr);
  argv[0] = const_cast<char*>(path.c_str());
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  ::execv(path.c_str(), argv.data());
  // Only when the exec failed.
  std::cerr << "uavplan: error: `bench peers` runs " << path << ", which failed to start: " << std::strerror(errno)
            << " (it is built with the program when UAVPLAN_WITH_PEERS is on, target uavplan_peers_cli, and "
               "installed beside it)\n";
  return 2;
}

}  // namespace uavplan::cli
