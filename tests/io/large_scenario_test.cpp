// A city of 10^5 polygon buildings (issue 30 item 5), written at run time into a
// temporary directory: it loads, every building arrives, and the map holds a point inside
// one of them as infeasible, naming it. The layout is scenarios/tools/make_city.py's (lots
// on a square lattice, star-shaped rings of 4-8 vertices round the lot centres), written
// here by the test's own code. Memory is not asserted (peak RSS depends on the allocator
// and on yaml-cpp's build): docs/performance.md, "Memory per building and per zone",
// measures it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {
namespace {

#ifdef UAVPLAN_SANITIZED
constexpr std::size_t city_buildings = 10'000;  // instrumented, every value costs ~10x
#else
constexpr std::size_t city_buildings = 100'000;
#endif

struct WrittenBuilding {
  std::string name;
  double height_m;
  Vec2 centre;
  std::vector<Vec2> ring;  // as written (rounded to 0.1 m)
};

/// The test's own point-in-ring rule (even-odd, by crossings of a ray towards +x).
bool inside(const Vec2& p, const std::vector<Vec2>& ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      in = !in;
    }
  }
  return in;
}

double round_tenth(double v) { return std::round(v * 10.0) / 10.0; }

/// Writes the city; returns every building as written. `start_z` and the start's place
/// are the caller's (a start inside a building makes the file fail).
std::vector<WrittenBuilding> write_city(const std::filesystem::path& file, std::size_t n, const std::string& start) {
  const double side = 15000.0;
  const Vec2 open_start(0.05 * side, 0.05 * side), open_goal(0.95 * side, 0.95 * side);
  // Lots on a square grid, less the open squares round the start and the goal: as many
  // per side as it takes to hold n (the open squares take a larger share of a coarse grid).
  auto open = [&](const Vec2& c, double lot) {
    return std::min((c - open_start).norm(), (c - open_goal).norm()) < 2.0 * lot + 100.0;
  };
  auto per_side = static_cast<std::size_t>(std::ceil(std::sqrt(double(n))));
  for (;; ++per_side) {
    const double lot = side / double(per_side);
    std::size_t lots = 0;
    for (std::size_t j = 0; j < per_side; ++j) {
      for (std::size_t i = 0; i < per_side; ++i) {
        lots += open({(double(i) + 0.5) * lot, (double(j) + 0.5) * lot}, lot) ? 0 : 1;
      }
    }
    if (lots >= n) break;
  }
  const double lot = side / double(per_side);
  std::mt19937 rng(30);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> vertices(4, 8);
  std::uniform_int_distribution<int> tenths(60, 800);
  std::vector<WrittenBuilding> out;
  out.reserve(n);
  std::ofstream f(file, std::ios::binary);
  f << "format_version: 1\nname: city\nmap:\n  bounds: {x_min_m: 0, x_max_m: 15000, y_min_m: 0, y_max_m: 15000}\n"
       "  resolution_m: 15\n  buildings:\n";
  char buf[64];
  for (std::size_t j = 0; j < per_side && out.size() < n; ++j) {
    for (std::size_t i = 0; i < per_side && out.size() < n; ++i) {
      const Vec2 c((double(i) + 0.5) * lot, (double(j) + 0.5) * lot);
      if (open(c, lot)) continue;
      WrittenBuilding b{"b" + std::to_string(i) + "-" + std::to_string(j), tenths(rng) / 10.0, c, {}};
      const int k = vertices(rng);
      for (int v = 0; v < k; ++v) {
        // One vertex per equal sector: the angles increase, so the ring is simple and
        // star-shaped round the centre (every gap below pi).
        const double a = (v + 0.1 + 0.8 * unit(rng)) * 2.0 * std::numbers::pi / k;
        const double r = (0.6 + 0.4 * unit(rng)) * 0.35 * lot;
        b.ring.emplace_back(round_tenth(c.x() + r * std::cos(a)), round_tenth(c.y() + r * std::sin(a)));
      }
      f << "    - {name: " << b.name << ", height_m: " << b.height_m << ", footprint: [";
      for (std::size_t v = 0; v < b.ring.size(); ++v) {
        std::snprintf(buf, sizeof buf, "%s[%.1f, %.1f]", v ? ", " : "", b.ring[v].x(), b.ring[v].y());
        f << buf;
      }
      f << "]}\n";
      out.push_back(std::move(b));
    }
  }
  f << "vehicle:\n  ceiling: {reference: above_datum, value_m: 300}\n"
    << "start: " << start << "\ngoal: {x_m: 14250, y_m: 14250, z_m: 150}\n";
  EXPECT_TRUE(f.good());
  EXPECT_EQ(out.size(), n);
  return out;
}

class LargeScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("uavplan-large-scenario-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(LargeScenario, HundredThousandBuildingsLoadAndAreHeldExactly) {
  const std::filesystem::path file = dir_ / "city.yaml";
  const std::vector<WrittenBuilding> written = write_city(file, city_buildings, "{x_m: 750, y_m: 750, z_m: 150}");
  const Scenario s = load_scenario_file(file);
  ASSERT_EQ(s.map.buildings.size(), city_buildings);
  ASSERT_NE(s.checked_map, nullptr);
  const EquivalentDigitalMap& map = *s.checked_map;
  ASSERT_EQ(map.spec().buildings.size(), city_buildings);
  // Every building arrives as written, in order.
  for (std::size_t k = 0; k < written.size(); k += 997) {
    EXPECT_EQ(s.map.buildings[k].name, written[k].name);
    EXPECT_EQ(s.map.buildings[k].height_m, written[k].height_m);
    EXPECT_EQ(s.map.buildings[k].footprint, written[k].ring);
  }
  // The centre of a building in the middle of the list, inside its ring by the test's own
  // rule: the map puts that building's roof there, and the validator refuses a point just
  // below the roof and one within the clearance above it, but not one high above.
  const WrittenBuilding& b = written[written.size() / 2];
  ASSERT_TRUE(inside(b.centre, b.ring));
  const auto roof = map.building_height_m(b.centre.x(), b.centre.y());
  ASSERT_TRUE(roof.has_value());
  EXPECT_EQ(*roof, b.height_m);
  const TrajectoryValidator validator(map, s.vehicle);
  EXPECT_FALSE(validator.point_ok({b.centre.x(), b.centre.y(), b.height_m - 1.0}));
  EXPECT_FALSE(validator.point_ok({b.centre.x(), b.centre.y(), b.height_m + 1.0}));
  EXPECT_TRUE(validator.point_ok({b.centre.x(), b.centre.y(), 200.0}));
  // The start and the goal, in open squares at 150 m, are what the loader checked.
  EXPECT_TRUE(validator.point_ok(s.start));
  EXPECT_TRUE(validator.point_ok(s.goal));
}

TEST_F(LargeScenario, StartInsideABuildingIsRefusedNamingIt) {
  // The building the start is put in is found among all the others by the loader's message.
  const std::size_t n = city_buildings / 10;
  std::vector<WrittenBuilding> probe = write_city(dir_ / "probe.yaml", n, "{x_m: 750, y_m: 750, z_m: 150}");
  const WrittenBuilding& b = probe[n / 3];
  ASSERT_TRUE(inside(b.centre, b.ring));
  const std::filesystem::path file = dir_ / "city.yaml";
  char start[96];
  std::snprintf(start, sizeof start, "{x_m: %.3f, y_m: %.3f, z_m: %.1f}", b.centre.x(), b.centre.y(), b.height_m / 2.0);
  write_city(file, n, start);
  try {
    (void)load_scenario_file(file);
    FAIL() << "a start inside building " << b.name << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.field(), "start");
    EXPECT_NE(e.reason().find("is below building '" + b.name + "'"), std::string::npos) << e.what();
  }
}

TEST(ScenarioValueLimit, DocumentsPastTheLimitAreRefusedBeforeTheTreeIsBuilt) {
  // 'x: [0, 0, 0]' holds six values: the mapping, its key, the list and its three items.
  const std::string text = "x: [0, 0, 0]\n";
  try {
    (void)load_scenario_text(text, "values.yaml", std::filesystem::current_path(), {.max_yaml_values = 5});
    FAIL() << "six values passed a limit of five";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "values.yaml");
    EXPECT_EQ(e.field(), "");
    EXPECT_NE(e.reason().find("more than 5 values"), std::string::npos) << e.what();
  }
  // At the limit the document is read, and refused for what it says.
  try {
    (void)load_scenario_text(text, "values.yaml", std::filesystem::current_path(), {.max_yaml_values = 6});
    FAIL() << "an unknown field was accepted";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "x"); }
}

}  // namespace
}  // namespace uavplan
