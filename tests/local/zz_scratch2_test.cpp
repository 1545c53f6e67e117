#include <gtest/gtest.h>
#include <cstdio>
#include <cmath>
#include "uavplan/io/scenario_loader.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
namespace uavplan {
TEST(Scratch, Scan) {
  const Scenario sc = builtin_paper_mountain();
  EquivalentDigitalMap map(sc.map);
  for (int deg = 0; deg < 180; deg += 10) {
    const double th = deg * M_PI / 180;
    double mx = 0;
    for (double s = -6500; s <= 6500; s += 50) {
      mx = std::max(mx, map.obstacle_height_m(32000 + s * std::cos(th), 15000 + s * std::sin(th)));
    }
    std::printf("deg=%d max=%.0f\n", deg, mx);
  }
  std::printf("ground at popup %.0f\n", map.obstacle_height_m(32000, 15000));
}
}
