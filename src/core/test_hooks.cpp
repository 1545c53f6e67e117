#include "uavplan/core/test_hooks.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

namespace uavplan::test_hooks {

namespace {

constexpr const char* names[] = {"search", "flight", "map-write", "figures"};

struct Asked {
  int phase = -1;  // none
  std::string file;
};

const Asked& asked() {
  static const Asked a = [] {
    Asked out;
    const char* v = std::getenv("UAVPLAN_TEST_READY");
    if (v == nullptr) return out;
    const char* colon = std::strchr(v, ':');
    if (colon == nullptr) return out;
    const std::string name(v, colon);
    for (int k = 0; k < int(std::size(names)); ++k)
      if (name == names[k]) out.phase = k;
    out.file = colon + 1;
    return out;
  }();
  return a;
}

}  // namespace

void under_way(Phase phase, const StopToken& stop) {
  const Asked& a = asked();
  if (a.phase != int(phase)) return;
  // Once per process: other threads in the same phase (a campaign's) go on.
  static std::atomic<bool> done{false};
  if (done.exchange(true)) return;
  std::ofstream(a.file) << names[a.phase] << '\n';
  const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (!stop.stop_requested() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace uavplan::test_hooks
