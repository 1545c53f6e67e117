#include "uavplan/scenario_io/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/polygon.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {
namespace {

const std::filesystem::path data_dir = UAVPLAN_TEST_DATA_DIR;
const std::filesystem::path scenario_dir = std::filesystem::path(UAVPLAN_SOURCE_DIR) / "scenarios";

constexpr double deg = std::numbers::pi / 180.0;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------------------
// The shipped scenes

TEST(ScenarioLoader, BuiltInIsTheShippedMountainFile) {
  // The YAML file is the single source of truth: the compiled-in copy is the same text.
  EXPECT_EQ(std::string(builtin_paper_mountain_yaml()), read_text(scenario_dir / "paper-mountain.yaml"));
  const Scenario s = builtin_paper_mountain();
  EXPECT_EQ(s.source, "<built-in paper-mountain>");
  EXPECT_EQ(s.name, "paper-mountain");
}

TEST(ScenarioLoader, PaperMountainMatchesSpecSection9) {
  const Scenario s = load_scenario_file(scenario_dir / "paper-mountain.yaml");
  EXPECT_EQ(s.map.bounds.x_min_m, 0.0);
  EXPECT_EQ(s.map.bounds.x_max_m, 50000.0);
  EXPECT_EQ(s.map.bounds.y_min_m, 0.0);
  EXPECT_EQ(s.map.bounds.y_max_m, 30000.0);
  EXPECT_EQ(s.map.resolution_m, 100.0);
  EXPECT_EQ(s.map.horizontal_unit_m, 1000.0);
  ASSERT_TRUE(s.map.base_terrain);
  const BaseTerrain& t = *s.map.base_terrain;
  EXPECT_EQ(t.a, 1.0);
  EXPECT_EQ(t.b, 0.3);
  EXPECT_EQ(t.c, 0.6);
  EXPECT_EQ(t.d, 0.2);
  EXPECT_EQ(t.e, 0.4);
  EXPECT_EQ(t.f, 0.5);
  EXPECT_EQ(t.g, 0.35);
  EXPECT_EQ(t.scale_m, 120.0);
  EXPECT_EQ(t.offset, 2.5);
  ASSERT_EQ(s.map.peaks.size(), 7u);
  const double peaks[7][5] = {{10, 8, 1900, 4, 4},  {18, 16, 2300, 5, 3.5}, {26, 9, 2100, 4.5, 5},
                              {28, 22, 1800, 4, 4}, {15, 25, 1600, 5, 4},   {36, 13, 1700, 3.5, 4.5},
                              {22, 4, 1500, 4, 3}};
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(i);
    EXPECT_DOUBLE_EQ(s.map.peaks[i].x_m, peaks[i][0] * 1000.0);
    EXPECT_DOUBLE_EQ(s.map.peaks[i].y_m, peaks[i][1] * 1000.0);
    EXPECT_DOUBLE_EQ(s.map.peaks[i].height_m, peaks[i][2]);
    EXPECT_DOUBLE_EQ(s.map.peaks[i].x_decay_m, peaks[i][3] * 1000.0);
    EXPECT_DOUBLE_EQ(s.map.peaks[i].y_decay_m, peaks[i][4] * 1000.0);
  }
  EXPECT_EQ(s.vehicle.ceiling.reference, Ceiling::Reference::AboveDatum);
  EXPECT_EQ(s.vehicle.ceiling.value_m, 1000.0);
  EXPECT_EQ(s.start, Vec3(2000, 2000, 600));
  EXPECT_EQ(s.goal, Vec3(35000, 20000, 900));
  EXPECT_EQ(s.vehicle.min_clearance_m, 40.0);
  EXPECT_NEAR(s.vehicle.max_turn_rad, 60 * deg, 1e-12);
  EXPECT_NEAR(s.vehicle.max_climb_rad, 30 * deg, 1e-12);
  EXPECT_FALSE(s.vehicle.max_range_m);
  EXPECT_EQ(s.vehicle.max_range_factor, 1.5);
  EXPECT_EQ(s.vehicle.speed_mps, 60.0);
  EXPECT_EQ(s.vehicle.min_leg_length_m, 1000.0);
  EXPECT_EQ(s.map.threats.size(), 2u);
  ASSERT_TRUE(s.origin);
  // Loading is deterministic: the built-in copy and the file give the same scene.
  const Scenario builtin = builtin_paper_mountain();
  EXPECT_EQ(builtin.start, s.start);
  EXPECT_EQ(builtin.map.peaks.size(), s.map.peaks.size());
  EXPECT_EQ(builtin.events.size(), s.events.size());
}

TEST(ScenarioLoader, PaperMountainEndpointsAreClearAndTheDirectLineIsNot) {
  const Scenario s = builtin_paper_mountain();
  const EquivalentDigitalMap map = planning_map(s);
  const TrajectoryValidator validator(map, s.vehicle);
  EXPECT_TRUE(validator.point_ok(s.start));
  EXPECT_TRUE(validator.point_ok(s.goal));
  // SPEC §9: about 160 m and 450 m above the ground.
  EXPECT_NEAR(s.start.z() - map.ground_height_m(s.start.x(), s.start.y()), 160.0, 15.0);
  EXPECT_NEAR(s.goal.z() - map.ground_height_m(s.goal.x(), s.goal.y()), 450.0, 15.0);
  const std::vector<Vec3> line{s.start, s.goal};
  const ValidationReport report = validator.validate(line, s.vehicle.resolved_max_range_m(s.start, s.goal));
  EXPECT_FALSE(report.feasible());
  EXPECT_GT(report.count(ViolationKind::Clearance), 0u);
  // The peaks on the way rise above what the ceiling allows: no altitude clears them.
  double highest = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const Vec3 p = s.start + (s.goal - s.start) * (k / 1000.0);
    highest = std::max(highest, map.obstacle_height_m(p.x(), p.y()));
  }
  EXPECT_GT(highest + s.vehicle.min_clearance_m, s.vehicle.ceiling.value_m);
}

TEST(ScenarioLoader, PaperMountainPopUpIsImpassableAndDetectedInFlight) {
  const Scenario s = builtin_paper_mountain();
  ASSERT_EQ(s.events.size(), 1u);
  const PopUpEvent& e = s.events[0];
  ASSERT_TRUE(e.threat);
  EXPECT_EQ(e.detection, PopUpEvent::Detection::Sensor);
  const Vec2 centre = e.anchor();
  EXPECT_LT((centre - Vec2(32000, 15000)).norm(), 1000.0);
  EXPECT_LT(s.vehicle.sensor_range_m, (centre - horizontal(s.start)).norm());
  EquivalentDigitalMap map = planning_map(s);
  map.add_threat(*e.threat);
  // Impassable under the ceiling within 1.5 km of its centre, in every direction.
  for (int k = 0; k < 16; ++k) {
    const double a = k * std::numbers::pi / 8.0;
    for (double r : {0.0, 750.0, 1500.0}) {
      const Vec2 p = centre + r * Vec2(std::cos(a), std::sin(a));
      EXPECT_GT(map.obstacle_height_m(p.x(), p.y()) + s.vehicle.min_clearance_m, s.vehicle.ceiling.value_m)
          << "at (" << p.x() << ", " << p.y() << ")";
    }
  }
}

TEST(ScenarioLoader, PaperUrbanLayout) {
  const Scenario s = load_scenario_file(scenario_dir / "paper-urban.yaml");
  EXPECT_EQ(s.name, "paper-urban");
  EXPECT_EQ(s.start, Vec3(300, 300, 60));
  EXPECT_EQ(s.goal, Vec3(4500, 2300, 100));
  EXPECT_EQ(s.map.horizontal_unit_m, 100.0);
  ASSERT_EQ(s.vehicle.ceiling.reference, Ceiling::Reference::AboveDatum);
  const double ceiling = s.vehicle.ceiling.value_m;
  std::size_t towers = 0;
  for (const Building& b : s.map.buildings) towers += b.height_m + s.vehicle.min_clearance_m > ceiling;
  EXPECT_GE(towers, 10u);
  EXPECT_LT(towers, s.map.buildings.size());  // others can be overflown

  const EquivalentDigitalMap map = planning_map(s);
  const TrajectoryValidator validator(map, s.vehicle);
  EXPECT_TRUE(validator.point_ok(s.start));
  EXPECT_TRUE(validator.point_ok(s.goal));
  const std::vector<Vec3> line{s.start, s.goal};
  EXPECT_FALSE(validator.validate(line, std::nullopt).feasible());

  // The new no-fly zone at the paper's (40, 15) sits in the gap between the two tower
  // districts through which the way to the goal runs, and is declared in flight.
  ASSERT_EQ(s.events.size(), 1u);
  const PopUpEvent& e = s.events[0];
  ASSERT_TRUE(e.no_fly_zone);
  EXPECT_EQ(e.detection, PopUpEvent::Detection::Broadcast);
  EXPECT_GT(e.appear_time_s, 0.0);
  EXPECT_EQ(e.anchor(), Vec2(4000, 1500));
  const Vec3 in_gap(4000, 1400, 150);  // a street crossing, below the ceiling
  EXPECT_TRUE(validator.point_ok(in_gap));
  EquivalentDigitalMap after = planning_map(s);
  after.add_no_fly_zone(*e.no_fly_zone);
  EXPECT_FALSE(TrajectoryValidator(after, s.vehicle).point_ok(in_gap));
}

TEST(ScenarioLoader, CommandsReuseTheMapTheLoaderBuiltOnlyWhileItStillMatches) {
  Scenario s = load_scenario_file(scenario_dir / "paper-mountain.yaml");
  ASSERT_TRUE(s.checked_map);
  EXPECT_EQ(shared_planning_map(s).get(), s.checked_map.get());

  // A threat added after loading must be on the map a command plans on.
  Threat extra;
  extra.name = "added-after-loading";
  extra.x_m = 45000;
  extra.y_m = 5000;
  extra.alpha = 500;
  Scenario with_threat = s;
  with_threat.map.threats.push_back(extra);
  const auto rebuilt = shared_planning_map(with_threat);
  EXPECT_NE(rebuilt.get(), s.checked_map.get());
  EXPECT_GT(rebuilt->threat_height_m(45000, 5000) - s.checked_map->threat_height_m(45000, 5000), 400.0);

  // So must a vehicle whose margin changed.
  Scenario wider = s;
  wider.vehicle.min_lateral_clearance_m += 25.0;
  const auto inflated = shared_planning_map(wider);
  EXPECT_NE(inflated.get(), s.checked_map.get());
  EXPECT_DOUBLE_EQ(inflated->lateral_margin_m(), s.checked_map->lateral_margin_m() + 25.0);

  // Without the loader's map, a command builds its own.
  Scenario no_cache = s;
  no_cache.checked_map.reset();
  EXPECT_NE(shared_planning_map(no_cache).get(), s.checked_map.get());
}

TEST(ScenarioLoader, EveryFieldIsRead) {
  const Scenario s = load_scenario_file(data_dir / "valid_every_field.yaml");
  EXPECT_EQ(s.name, "every-field");
  EXPECT_EQ(s.description, "a scenario that sets every field");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  ASSERT_TRUE(s.origin);
  EXPECT_EQ(s.origin->latitude_deg, -33.5);
  EXPECT_EQ(s.origin->longitude_deg, 151.25);
  EXPECT_EQ(s.origin->altitude_m, 12.5);
  EXPECT_EQ(s.map.bounds.x_min_m, -2000.0);
  EXPECT_EQ(s.map.resolution_m, 50.0);
  EXPECT_EQ(s.map.horizontal_unit_m, 500.0);
  ASSERT_TRUE(s.map.base_terrain);
  EXPECT_EQ(s.map.base_terrain->g, 0.7);
  EXPECT_EQ(s.map.base_terrain->offset, 3.0);
  ASSERT_EQ(s.map.peaks.size(), 2u);
  EXPECT_EQ(s.map.peaks[0].name, "knoll");
  EXPECT_EQ(s.map.peaks[1].name, "peak 1");  // default name
  ASSERT_EQ(s.map.threats.size(), 1u);
  EXPECT_EQ(s.map.threats[0].n, 1.5);
  EXPECT_EQ(s.map.threats[0].d, 0.25);
  ASSERT_EQ(s.map.buildings.size(), 2u);
  // Box shorthand: centre and size become a four-vertex footprint.
  const auto& box = s.map.buildings[0].footprint;
  ASSERT_EQ(box.size(), 4u);
  EXPECT_EQ(box[0], Vec2(950, 1980));
  EXPECT_EQ(box[2], Vec2(1050, 2020));
  EXPECT_EQ(s.map.buildings[1].footprint.size(), 7u);
  EXPECT_EQ(s.map.buildings[1].height_m, 60.0);
  ASSERT_EQ(s.map.no_fly_zones.size(), 2u);
  EXPECT_EQ(s.map.no_fly_zones[0].shape, NoFlyZone::Shape::Circle);
  EXPECT_TRUE(std::isinf(s.map.no_fly_zones[0].ceiling_m));  // default band: ground to infinity
  EXPECT_EQ(s.map.no_fly_zones[1].shape, NoFlyZone::Shape::Polygon);
  EXPECT_EQ(s.map.no_fly_zones[1].floor_m, 100.0);
  EXPECT_EQ(s.map.no_fly_zones[1].ceiling_m, 400.0);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].appear_time_s, 30.5);
  EXPECT_EQ(s.events[0].detection, PopUpEvent::Detection::Sensor);
  ASSERT_TRUE(s.events[0].threat);
  EXPECT_EQ(s.events[0].threat->name, "late-threat");  // takes the event's name
  EXPECT_EQ(s.events[1].detection, PopUpEvent::Detection::Broadcast);
  EXPECT_EQ(s.events[1].appear_time_s, 0.0);
  ASSERT_TRUE(s.events[1].no_fly_zone);
  EXPECT_EQ(s.events[1].no_fly_zone->ceiling_m, 1000.0);
  const VehicleLimits& v = s.vehicle;
  EXPECT_EQ(v.speed_mps, 22.5);
  EXPECT_EQ(v.min_leg_length_m, 150.0);
  ASSERT_TRUE(v.max_range_m);
  EXPECT_EQ(*v.max_range_m, 20000.0);
  EXPECT_EQ(v.min_clearance_m, 25.0);
  EXPECT_NEAR(v.max_turn_rad, 45 * deg, 1e-12);
  EXPECT_NEAR(v.max_climb_rad, 20 * deg, 1e-12);
  EXPECT_EQ(v.ceiling.reference, Ceiling::Reference::AboveGround);
  EXPECT_EQ(v.ceiling.value_m, 400.0);
  EXPECT_EQ(v.sensor_range_m, 750.0);
  EXPECT_NEAR(v.max_yaw_rate_radps, 18 * deg, 1e-12);
  EXPECT_NEAR(v.max_pitch_rate_radps, 9 * deg, 1e-12);
  EXPECT_EQ(s.cost.length, 2.0);
  EXPECT_EQ(s.cost.exposure, 0.0);
  EXPECT_EQ(s.start, Vec3(-1500, -500, 120));
}

TEST(ScenarioLoader, DefaultsArePapersWhenVehicleAndCostAreOmitted) {
  const Scenario s = load_scenario_text(
      "map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, resolution_m: 10}\n"
      "start: {x_m: 100, y_m: 100, z_m: 50}\ngoal: {x_m: 900, y_m: 900, z_m: 50}\n",
      "inline");
  const VehicleLimits defaults;
  EXPECT_EQ(s.vehicle.min_clearance_m, defaults.min_clearance_m);
  EXPECT_EQ(s.vehicle.max_turn_rad, defaults.max_turn_rad);
  EXPECT_EQ(s.vehicle.max_range_factor, 1.5);
  EXPECT_EQ(s.vehicle.ceiling.reference, Ceiling::Reference::None);
  EXPECT_EQ(s.cost.length, 1.0);
  EXPECT_EQ(s.map.horizontal_unit_m, 1000.0);
  EXPECT_FALSE(s.map.base_terrain);
  EXPECT_FALSE(s.origin);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.source, "inline");
}

TEST(ScenarioLoader, FileNameIsTheDefaultName) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "uavplan_loader_test_name";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "my-scene.yaml";
  std::ofstream(file) << "map: {bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}, "
                         "resolution_m: 10}\nstart: {x_m: 100, y_m: 100, z_m: 50}\n"
                         "goal: {x_m: 900, y_m: 900, z_m: 50}\n";
  EXPECT_EQ(load_scenario_file(file).name, "my-scene");
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------
// Malformed files: each names the field and the reason.

struct BadCase {
  const char* file;
  const char* field;
  const char* reason;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

class MalformedScenario : public testing::TestWithParam<BadCase> {};

TEST_P(MalformedScenario, NamesFileFieldAndReason) {
  const BadCase& c = GetParam();
  const std::filesystem::path path = data_dir / c.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    load_scenario_file(path);
    FAIL() << c.file << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.file), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    DataFiles, MalformedScenario,
    testing::Values(
        BadCase{"bad_unknown_top_field.yaml", "colour", "unknown field (allowed here: format_version"},
        BadCase{"bad_unknown_nested_field.yaml", "map.peaks[0].heigth_m", "unknown field"},
        BadCase{"bad_wrong_type_resolution.yaml", "map.resolution_m", "expected a number, got 'fine'"},
        BadCase{"bad_quoted_number.yaml", "map.resolution_m", "quoted text"},
        BadCase{"bad_negative_resolution.yaml", "map.resolution_m", "greater than 0"},
        BadCase{"bad_nan_peak_height.yaml", "map.peaks[0].height_m", "finite"},
        BadCase{"bad_infinite_start.yaml", "start.z_m", "finite"},
        BadCase{"bad_huge_grid.yaml", "map.resolution_m", "more than the limit"},
        BadCase{"bad_missing_goal.yaml", "goal", "missing required field"},
        BadCase{"bad_inverted_bounds.yaml", "map.bounds.x_max_m", "greater than x_min_m"},
        BadCase{"bad_start_outside_map.yaml", "start", "outside the map bounds"},
        BadCase{"bad_start_below_terrain.yaml", "start", "below the terrain"},
        BadCase{"bad_goal_in_no_fly_zone.yaml", "goal", "inside no-fly zone 'airport'"},
        BadCase{"bad_start_in_building.yaml", "start", "building 'tower'"},
        BadCase{"bad_goal_above_ceiling.yaml", "goal", "above the ceiling"},
        BadCase{"bad_event_with_both.yaml", "events[0]", "exactly one of threat or no_fly_zone"},
        BadCase{"bad_event_with_neither.yaml", "events[0]", "exactly one of threat or no_fly_zone"},
        BadCase{"bad_polygon_two_vertices.yaml", "map.buildings[0].footprint", "at least 3 vertices"},
        BadCase{"bad_threat_zero_b.yaml", "map.threats[0].b", "greater than 0"},
        BadCase{"bad_climb_angle_out_of_range.yaml", "vehicle.max_climb_deg", "(0, 90] degrees"},
        BadCase{"bad_no_fly_floor_above_ceiling.yaml", "map.no_fly_zones[0].floor_m", "below ceiling_m"},
        BadCase{"bad_both_range_limits.yaml", "vehicle.max_range_m", "either max_range_m or max_range_factor"},
        BadCase{"bad_zero_leg_length.yaml", "vehicle.min_leg_length_m", "greater than 0"},
        BadCase{"bad_negative_weight.yaml", "cost.w_exposure", "must not be negative"},
        BadCase{"bad_bad_ceiling_reference.yaml", "vehicle.ceiling.reference", "above_datum or above_ground"},
        BadCase{"bad_yaml_syntax_error.yaml", "", "YAML syntax error at line 6"},
        BadCase{"bad_peaks_not_a_list.yaml", "map.peaks", "expected a list"},
        BadCase{"bad_unsupported_version.yaml", "format_version", "unsupported version 2"},
        BadCase{"bad_range_shorter_than_line.yaml", "vehicle.max_range_m", "shorter than the straight-line"}),
    // Named by the file, not by the struct's bytes (pointers that change from run to run).
    [](const testing::TestParamInfo<BadCase>& param_info) {
      std::string name = std::filesystem::path(param_info.param.file).stem().string();
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

// Inline cases that are easier to build in code than to store.

std::string tiny_with(const std::string& extra_map, const std::string& extra_top = "") {
  return "map:\n  bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}\n"
         "  resolution_m: 10\n" +
         extra_map + "start: {x_m: 100, y_m: 100, z_m: 50}\ngoal: {x_m: 900, y_m: 900, z_m: 50}\n" + extra_top;
}

void expect_error(const std::string& text, const std::string& field, const std::string& reason) {
  try {
    load_scenario_text(text, "inline.yaml");
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "inline.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoader, RejectsTextThatIsNotUtf8) {
  // A Latin-1 e-acute in a name would later break every JSON and KML writer.
  expect_error(tiny_with("", "name: caf\xe9\n"), "", "not valid UTF-8");
  EXPECT_NO_THROW(load_scenario_text(tiny_with("", "name: caf\xc3\xa9\n"), "inline.yaml"));
}

TEST(ScenarioLoader, RejectsTooManyItems) {
  // The count is checked before any item is read, so the items need not be peaks.
  std::string peaks = "  peaks: [0";
  for (int i = 0; i < 10000; ++i) peaks += ",0";
  expect_error(tiny_with(peaks + "]\n"), "map.peaks", "more than the limit");
}

// Found by the fuzzer: a description with a control character did not read back as written.
TEST(ScenarioLoader, ANameOrDescriptionWithAControlCharacterIsRefused) {
  expect_error("description: \"a\\x01b\"\n" + tiny_with(""), "description", "control characters");
  expect_error("name: \"a\\0b\"\n" + tiny_with(""), "name", "control characters");
}

TEST(ScenarioLoader, TheMapsSizeIsBoundedByAMemoryBudgetTheScenarioCanSet) {
  // 10,404 nodes of three grids (ground, low ground, floor) at 8.25 bytes a node: 0.25 MB.
  expect_error(tiny_with("  memory_budget_mb: 0.1\n"), "map.resolution_m",
               "about 0.2 MB, more than the limit of 0.1 MB (map.memory_budget_mb)");
  const Scenario s = load_scenario_text(tiny_with("  memory_budget_mb: 0.3\n"), "inline.yaml");
  EXPECT_EQ(s.map.memory_budget_bytes, 0.3 * 1048576.0);
  expect_error(tiny_with("  memory_budget_mb: -1\n"), "map.memory_budget_mb", "");
  // A budget no machine has bounds nothing (the map would be swapped or killed): refused.
  expect_error(tiny_with("  memory_budget_mb: 1e12\n"), "map.memory_budget_mb", "MB of memory");
  // 50 km square at 10 m (2.5 x 10^7 nodes, over the 2 x 10^7 of the old node cap) fits the
  // default budget.
  const Scenario large = load_scenario_text(
      "map:\n  bounds: {x_min_m: 0, x_max_m: 50000, y_min_m: 0, y_max_m: 50000}\n  resolution_m: 10\n"
      "start: {x_m: 100, y_m: 100, z_m: 50}\ngoal: {x_m: 900, y_m: 900, z_m: 50}\n",
      "inline.yaml");
  EXPECT_GT(HeightGrid::node_count(large.map.bounds, large.map.resolution_m), 2.0e7);
  ASSERT_TRUE(large.checked_map);
  EXPECT_FALSE(large.checked_map->floor_dilated_everywhere());
}

TEST(ScenarioLoader, ReadsWhenTheFloorIsDilated) {
  EXPECT_EQ(load_scenario_text(tiny_with(""), "inline.yaml").map.floor_build, FloorBuild::automatic);
  EXPECT_EQ(load_scenario_text(tiny_with("  floor_build: whole\n"), "inline.yaml").map.floor_build, FloorBuild::whole);
  EXPECT_EQ(load_scenario_text(tiny_with("  floor_build: on_demand\n"), "inline.yaml").map.floor_build,
            FloorBuild::on_demand);
  expect_error(tiny_with("  floor_build: lazy\n"), "map.floor_build", "must be automatic, whole or on_demand");
}

TEST(ScenarioLoader, ACallerCanLowerTheNodeLimitButNotRaiseIt) {
  // The tiny map is 1 km square at 10 m cells; the loader counts (1000 / 10 + 2)^2 =
  // 10,404 nodes (HeightGrid::node_count, which allows a node past each far edge).
  const std::string text = tiny_with("");
  EXPECT_NO_THROW(load_scenario_text(text, "inline.yaml", std::filesystem::current_path(),
                                     ScenarioLimits{.max_grid_nodes = 10404}));
  try {
    load_scenario_text(text, "inline.yaml", std::filesystem::current_path(), ScenarioLimits{.max_grid_nodes = 10403});
    FAIL() << "a 10,404-node map was accepted under a limit of 10,403";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "map.resolution_m");
    EXPECT_NE(e.reason().find("10404 nodes, more than the limit of 10403"), std::string::npos) << e.what();
  }
  // 100 km square at 10 m built whole: 10^8 nodes, 2.4 GB of grids, past the default
  // memory budget whatever the caller asks.
  const std::string huge =
      "map:\n  bounds: {x_min_m: 0, x_max_m: 100000, y_min_m: 0, y_max_m: 100000}\n"
      "  resolution_m: 10\n  floor_build: whole\nstart: {x_m: 100, y_m: 100, z_m: 50}\n"
      "goal: {x_m: 900, y_m: 900, z_m: 50}\n";
  try {
    load_scenario_text(huge, "inline.yaml", std::filesystem::current_path(), ScenarioLimits{.max_grid_nodes = 1e12});
    FAIL() << "a 10^8-node map was accepted under a caller's limit of 10^12";
  } catch (const InputError& e) {
    // The loader's own refusal, before any map is built, at the library's bound.
    EXPECT_EQ(e.field(), "map.resolution_m") << e.what();
    EXPECT_NE(e.reason().find("more than the limit of 2048 MB (map.memory_budget_mb)"), std::string::npos) << e.what();
  }
  // Built where read (the automatic build) the same map allocates its grids' block
  // summaries alone, 80 MB, and its ground is sampled where read: it is not refused for
  // memory it never takes.
  std::string where_read = huge;
  where_read.erase(where_read.find("  floor_build: whole\n"), std::string("  floor_build: whole\n").size());
  const Scenario s = load_scenario_text(where_read, "inline.yaml", std::filesystem::current_path(),
                                        ScenarioLimits{.max_grid_nodes = 1e12});
  ASSERT_TRUE(s.checked_map);
  ASSERT_TRUE(s.checked_map->ground_tiles().has_value());
  EXPECT_LT(s.checked_map->ground_tiles()->filled, s.checked_map->ground_tiles()->total / 100);
}

TEST(ScenarioLoader, RejectsEmptyAndNonMappingDocuments) {
  expect_error("", "", "empty");
  expect_error("# only a comment\n", "", "empty");
  expect_error("- 1\n- 2\n", "", "expected a mapping");
  expect_error("just text", "", "expected a mapping");
}

TEST(ScenarioLoader, RejectsDuplicateKeys) {
  expect_error(tiny_with("  resolution_m: 20\n"), "map.resolution_m", "given twice");
}

TEST(ScenarioLoader, RejectsDeepNestingWithoutCrashing) {
  std::string deep = "map: ";
  for (int i = 0; i < 5000; ++i) deep += "[";
  expect_error(deep, "", "YAML syntax error");
}

TEST(ScenarioLoader, RejectsBadValuesInline) {
  expect_error(tiny_with("  horizontal_unit_m: 0\n"), "map.horizontal_unit_m", "greater than 0");
  expect_error(tiny_with("  peaks:\n    - {x_m: 1, y_m: 1, height_m: 1, x_decay_m: 0, y_decay_m: 1}\n"),
               "map.peaks[0].x_decay_m", "greater than 0");
  expect_error(tiny_with("  peaks:\n    - {x_m: 1, y_m: 1, height_m: -5, x_decay_m: 1, y_decay_m: 1}\n"),
               "map.peaks[0].height_m", "must not be negative");
  expect_error(tiny_with("  threats:\n    - {x_m: 1, y_m: 1, alpha: 5, b: 1, c: 1, d: -1, n: 1}\n"), "map.threats[0].d",
               "greater than 0");
  expect_error(tiny_with("  threats:\n    - {x_m: 1, y_m: 1, alpha: 5, b: 1, c: 1, d: 1, n: 0}\n"), "map.threats[0].n",
               "greater than 0");
  expect_error(tiny_with("  buildings:\n    - {x_m: 500, y_m: 500, width_m: 10, height_m: 20}\n"),
               "map.buildings[0].depth_m", "missing required field");
  expect_error(tiny_with("  buildings:\n    - {x_m: 500, footprint: [[0, 0], [1, 0], [1, 1]], height_m: 20}\n"),
               "map.buildings[0]", "not both");
  expect_error(tiny_with("  buildings:\n    - {footprint: [[0, 0], [1, 0], [2, 0]], height_m: 20}\n"),
               "map.buildings[0].footprint", "zero area");
  expect_error(tiny_with("  buildings:\n    - {footprint: [[0, 0], [1, 0], [1]], height_m: 20}\n"),
               "map.buildings[0].footprint[2]", "expected a vertex");
  expect_error(
      tiny_with("  no_fly_zones:\n    - {circle: {x_m: 1, y_m: 1, radius_m: 5}, polygon: [[0, 0], [1, 0], [1, 1]]}\n"),
      "map.no_fly_zones[0]", "exactly one of circle, polygon or polygon_lat_lon");
  expect_error(tiny_with("", "vehicle: {max_turn_deg: 0}\n"), "vehicle.max_turn_deg", "(0, 180]");
  expect_error(tiny_with("", "vehicle: {max_range_factor: 0.9}\n"), "vehicle.max_range_factor", "at least 1");
  expect_error(tiny_with("", "vehicle: {speed_mps: -1}\n"), "vehicle.speed_mps", "greater than 0");
  expect_error(tiny_with("", "vehicle: {min_clearance_m: -1}\n"), "vehicle.min_clearance_m", "negative");
  expect_error(tiny_with("", "cost: {w_length: 0}\n"), "cost.w_length", "greater than 0");
  expect_error(tiny_with("", "seed: -3\n"), "seed", "non-negative integer");
  expect_error(tiny_with("", "seed: 1.5\n"), "seed", "non-negative integer");
  expect_error(tiny_with("", "geo_origin: {latitude_deg: 91, longitude_deg: 0}\n"), "geo_origin.latitude_deg",
               "[-90, 90]");
  expect_error(
      tiny_with("", "events:\n  - {detection: radar, threat: {x_m: 1, y_m: 1, alpha: 1, b: 1, c: 1, d: 1, n: 1}}\n"),
      "events[0].detection", "sensor or broadcast");
  expect_error(
      tiny_with("", "events:\n  - {appear_time_s: -1, threat: {x_m: 1, y_m: 1, alpha: 1, b: 1, c: 1, d: 1, n: 1}}\n"),
      "events[0].appear_time_s", "negative");
  expect_error(tiny_with("", "events:\n  - {threat: {x_m: 5000, y_m: 1, alpha: 1, b: 1, c: 1, d: 1, n: 1}}\n"),
               "events[0].threat", "outside the map");
  // A zone event may cross the map's edge (its centre off the map), not lie wholly off it.
  EXPECT_NO_THROW(load_scenario_text(
      tiny_with("", "events:\n  - {no_fly_zone: {circle: {x_m: 1100, y_m: 500, radius_m: 200}}}\n"), "inline.yaml"));
  EXPECT_NO_THROW(load_scenario_text(
      tiny_with("", "events:\n  - {no_fly_zone: {polygon: [[900, 400], [1400, 400], [1400, 500], [900, 500]]}}\n"),
      "inline.yaml"));
  expect_error(tiny_with("", "events:\n  - {no_fly_zone: {circle: {x_m: 1300, y_m: 500, radius_m: 200}}}\n"),
               "events[0].no_fly_zone", "wholly outside the map");
  expect_error(tiny_with("", "name: [a, b]\n"), "name", "expected a text value");
  expect_error(tiny_with("  bounds_extra: 1\n"), "map.bounds_extra", "unknown field");
  expect_error(tiny_with("  resolution_m_typo: 1\n"), "map.resolution_m_typo", "unknown field");
  expect_error(tiny_with("", "start_m: 1\n"), "start_m", "unknown field");
  expect_error(tiny_with("  peaks:\n    - {x_m: 1e400, y_m: 1, height_m: 1, x_decay_m: 1, y_decay_m: 1}\n"),
               "map.peaks[0].x_m", "finite");
  expect_error(tiny_with("  peaks:\n    - {x_m: 1e12, y_m: 1, height_m: 1, x_decay_m: 1, y_decay_m: 1}\n"),
               "map.peaks[0].x_m", "beyond the limit");
  // Heights that would overflow the fused map (and turn into NaN) are refused.
  expect_error(tiny_with("  peaks:\n    - {x_m: 1, y_m: 1, height_m: 1e300, x_decay_m: 1, y_decay_m: 1}\n"),
               "map.peaks[0].height_m", "beyond the limit");
  expect_error(tiny_with("  threats:\n    - {x_m: 500, y_m: 500, alpha: 1, b: 1e-300, c: 1, d: 1, n: 2}\n"),
               "map.threats[0].alpha", "beyond the limit");
  expect_error(tiny_with("  base_terrain: {a: 0, b: 0, c: 0, d: 0, e: 0, f: 0, g: 0, scale_m: 1e300}\n"),
               "map.base_terrain.scale_m", "beyond the limit");
  expect_error(tiny_with("  buildings:\n    - {x_m: 500, y_m: 500, width_m: 10, depth_m: 10, height_m: 2e5}\n"),
               "map.buildings[0].height_m", "beyond the limit");
  expect_error(
      "map:\n  bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}\n  resolution_m: 10\n"
      "start: {x_m: 100, y_m: 100, z_m: 50}\ngoal: {x_m: 100, y_m: 100, z_m: 50}\n",
      "goal", "coincides with the start");
}

// ---------------------------------------------------------------------------------------
// Rings that cross or overlap themselves (issue 36, item 1): the even-odd point test reads
// their inside as outside, so every zone and footprint ring is refused if it has one.

const std::filesystem::path findings_dir = std::filesystem::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings";

void expect_file_refused(const std::string& name, const std::string& field, const std::string& reason) {
  const std::filesystem::path path = findings_dir / name;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    load_scenario_file(path);
    FAIL() << name << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find("the ring crosses or overlaps itself"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoader, RefusesTheSelfCrossingZonesOfFindingsM1) {
  // Each had its goal inside the zone and was accepted. The edges and points are where the
  // rings first meet themselves: the doubled square's last edge of the first copy ends on
  // its first edge, as does the keyhole's outer square; the pentagram's first edge crosses
  // its horizontal bar at y = 5927.1.
  expect_file_refused("M1a-doubled-ring-goal-inside-accepted.yaml", "map.no_fly_zones[0].polygon",
                      "edge 0 (8000, 3000)-(12000, 3000) meets edge 3 (8000, 7000)-(8000, 3000) at (8000, 3000) m");
  expect_file_refused("M1b-pentagram-goal-inside-accepted.yaml", "map.no_fly_zones[0].polygon",
                      "edge 0 (10000, 8000)-(11763.4, 2572.9) meets edge 2 (7146.8, 5927.1)-(12853.2, 5927.1) at (");
  expect_file_refused("M1c-keyhole-goal-inside-accepted.yaml", "map.no_fly_zones[0].polygon",
                      "edge 0 (8000, 3000)-(12000, 3000) meets edge 3 (8000, 7000)-(8000, 3000) at (8000, 3000) m");
}

TEST(ScenarioLoader, RefusesASelfCrossingPopUpZoneAtLoadTime) {
  // M1d broadcast the doubled square in flight, and the vehicle held inside it.
  expect_file_refused("M1d-doubled-ring-hold-inside.yaml", "events[0].no_fly_zone.polygon", "meets edge 3");
}

TEST(ScenarioLoader, TheSquareOfM1aGivenOnceRefusesTheGoalInstead) {
  // The control: the refusal above is the ring's, not the goal's place.
  const std::string text = read_text(findings_dir / "M1a-doubled-ring-goal-inside-accepted.yaml");
  const std::string doubled = ", [8000, 3000], [12000, 3000], [12000, 7000], [8000, 7000]]";
  const std::size_t at = text.find(doubled);
  ASSERT_NE(at, std::string::npos);
  const std::string once = text.substr(0, at) + "]" + text.substr(at + doubled.size());
  expect_error(once, "goal", "inside no-fly zone 'doubled-square'");
}

TEST(ScenarioLoader, EveryRingOfTheFormatObeysTheOneRule) {
  const std::string bow_tie = "[[400, 400], [600, 600], [600, 400], [400, 600]]";
  expect_error(tiny_with("  buildings:\n    - {footprint: " + bow_tie + ", height_m: 20}\n"),
               "map.buildings[0].footprint",
               "edge 0 (400, 400)-(600, 600) meets edge 2 (600, 400)-(400, 600) at (500, 500) m");
  expect_error(tiny_with("  no_fly_zones:\n    - {polygon: " + bow_tie + "}\n"), "map.no_fly_zones[0].polygon",
               "crosses or overlaps itself");
  expect_error(tiny_with("", "events:\n  - {no_fly_zone: {polygon: " + bow_tie + "}}\n"),
               "events[0].no_fly_zone.polygon", "crosses or overlaps itself");
  // The same in WGS84: the point is in local metres, in the frame at geo_origin.
  expect_error(tiny_with("  no_fly_zones:\n    - {polygon_lat_lon: [[0.004, 0.004], [0.005, 0.005], [0.004, 0.005], "
                         "[0.005, 0.004]]}\n",
                         "geo_origin: {latitude_deg: 0, longitude_deg: 0}\n"),
               "map.no_fly_zones[0].polygon_lat_lon", "crosses or overlaps itself");
  // A vertex written twice in a row is a repeated vertex too.
  expect_error(tiny_with("  no_fly_zones:\n    - {polygon: [[400, 400], [600, 400], [600, 400], [600, 600]]}\n"),
               "map.no_fly_zones[0].polygon", "at (600, 400) m");
}

TEST(ScenarioLoader, RingsClosedByTheirFirstVertexAndConcaveRingsAreAccepted) {
  const Scenario s = load_scenario_text(
      tiny_with("  buildings:\n    - {footprint: [[400, 400], [600, 400], [600, 600], [400, 400]], height_m: 20}\n"
                "  no_fly_zones:\n    - {polygon: [[300, 300], [700, 300], [700, 700], [600, 700], [600, 400], "
                "[400, 400], [400, 700], [300, 700]]}\n"),
      "inline.yaml");
  ASSERT_EQ(s.map.buildings.size(), 1u);
  EXPECT_EQ(s.map.buildings[0].footprint.size(), 4u);
  ASSERT_EQ(s.map.no_fly_zones.size(), 1u);
  EXPECT_EQ(s.map.no_fly_zones[0].polygon.size(), 8u);
}

// ---------------------------------------------------------------------------------------
// Building heights above the ground (issue 36, item 4)

/// A 1 km square on eq. 8 with only sin(y) + sin(x) left, 100 m a unit of the formula:
/// ground = 100 (sin(x / 1000) + sin(y / 1000)), rising to the north-east everywhere on it.
std::string slope_with(const std::string& extra_map) {
  return "map:\n  bounds: {x_min_m: 0, x_max_m: 1000, y_min_m: 0, y_max_m: 1000}\n"
         "  resolution_m: 10\n"
         "  base_terrain: {a: 0, b: 1, c: 0, d: 0, e: 0, f: 0, g: 0, scale_m: 100}\n" +
         extra_map + "start: {x_m: 100, y_m: 100, z_m: 100}\ngoal: {x_m: 900, y_m: 900, z_m: 300}\n";
}

double slope_ground_m(double x_m, double y_m) { return 100.0 * (std::sin(x_m / 1000.0) + std::sin(y_m / 1000.0)); }

TEST(ScenarioLoader, AboveGroundRoofsStandAboveTheHighestGroundUnderThem) {
  const Scenario s = load_scenario_text(
      slope_with("  buildings:\n"
                 "    - {name: box, x_m: 500, y_m: 500, width_m: 100, depth_m: 60, height_m: 30, height_reference: "
                 "above_ground}\n"
                 "    - {name: shed, footprint: [[300, 700], [360, 690], [330, 740]], height_m: 8, height_reference: "
                 "above_ground}\n"
                 "    - {name: datum, x_m: 700, y_m: 300, width_m: 40, depth_m: 40, height_m: 250}\n"),
      "inline.yaml");
  ASSERT_EQ(s.map.buildings.size(), 3u);
  // The ground rises towards +x and +y, so the highest ground under a footprint is at one
  // of its vertices: (550, 530) for the box, the higher of (330, 740) and (360, 690) for
  // the shed.
  EXPECT_NEAR(s.map.buildings[0].height_m, 30.0 + slope_ground_m(550, 530), 1e-9);
  EXPECT_NEAR(s.map.buildings[1].height_m, 8.0 + std::max(slope_ground_m(330, 740), slope_ground_m(360, 690)), 1e-9);
  // The default is unchanged: above the datum, as given.
  EXPECT_EQ(s.map.buildings[2].height_m, 250.0);
  EXPECT_TRUE(s.notes.empty()) << s.notes.front();
}

TEST(ScenarioLoader, AMapWideBuildingHeightReferenceCanBeOverriddenPerBuilding) {
  const Scenario s = load_scenario_text(
      slope_with(
          "  building_height_reference: above_ground\n  buildings:\n"
          "    - {x_m: 500, y_m: 500, width_m: 100, depth_m: 100, height_m: 30}\n"
          "    - {x_m: 700, y_m: 300, width_m: 40, depth_m: 40, height_m: 250, height_reference: above_datum}\n"),
      "inline.yaml");
  ASSERT_EQ(s.map.buildings.size(), 2u);
  EXPECT_NEAR(s.map.buildings[0].height_m, 30.0 + slope_ground_m(550, 550), 1e-9);
  EXPECT_EQ(s.map.buildings[1].height_m, 250.0);
}

TEST(ScenarioLoader, BadBuildingHeightReferences) {
  expect_error(slope_with("  buildings:\n    - {x_m: 500, y_m: 500, width_m: 10, depth_m: 10, height_m: 30, "
                          "height_reference: agl}\n"),
               "map.buildings[0].height_reference", "above_datum or above_ground");
  expect_error(slope_with("  building_height_reference: ground\n"), "map.building_height_reference",
               "above_datum or above_ground");
  expect_error(slope_with("  buildings:\n    - {x_m: 500, y_m: 500, width_m: 10, depth_m: 10, height_m: 0, "
                          "height_reference: above_ground}\n"),
               "map.buildings[0].height_m", "greater than 0");
}

TEST(ScenarioLoader, RoofsUnderTheGroundOfFindingM4AreNamedInTheNotes) {
  // Ten 70 m roofs given above the datum on slopes 700-880 m high: the default is kept, and
  // each building is named with its roof and the ground that buries it.
  const Scenario s = load_scenario_file(findings_dir / "M4-roofs-under-the-ground-no-warning.yaml");
  ASSERT_EQ(s.map.buildings.size(), 10u);
  ASSERT_EQ(s.notes.size(), 10u);
  for (std::size_t i = 0; i < s.map.buildings.size(); ++i) {
    const Building& b = s.map.buildings[i];
    EXPECT_EQ(b.height_m, 70.0);
    const std::string& note = s.notes[i];
    EXPECT_NE(note.find("building '" + b.name + "' (map.buildings[" + std::to_string(i) + "])"), std::string::npos)
        << note;
    EXPECT_NE(note.find("its roof, 70 m above the datum, is at or below the ground under its footprint"),
              std::string::npos)
        << note;
    EXPECT_NE(note.find("building heights are measured above the datum"), std::string::npos) << note;
  }
  // The ground named is the highest of eqs. 8-9 at the box's corners, where its sides cross
  // the 100 m grid's lines and at the grid's nodes inside it: above the roof.
  const AnalyticTerrain terrain(s.map.base_terrain, s.map.peaks, s.map.horizontal_unit_m);
  const MapBounds box = polygon_bounds(s.map.buildings[0].footprint);
  double highest = -1e9;
  const auto sample = [&](double x, double y) { highest = std::max(highest, terrain.height_m(x, y)); };
  for (const double y : {box.y_min_m, box.y_max_m})
    for (const double x : {box.x_min_m, box.x_max_m}) sample(x, y);
  for (double x = std::ceil(box.x_min_m / 100) * 100; x <= box.x_max_m; x += 100) {
    sample(x, box.y_min_m);
    sample(x, box.y_max_m);
    for (double y = std::ceil(box.y_min_m / 100) * 100; y <= box.y_max_m; y += 100) sample(x, y);
  }
  for (double y = std::ceil(box.y_min_m / 100) * 100; y <= box.y_max_m; y += 100) {
    sample(box.x_min_m, y);
    sample(box.x_max_m, y);
  }
  EXPECT_GT(highest, 70.0);
  std::ostringstream text;
  text << "which reaches " << std::round(highest * 10) / 10 << " m";
  EXPECT_NE(s.notes[0].find(text.str()), std::string::npos) << s.notes[0] << "\nexpected " << text.str();
}

TEST(ScenarioLoader, RoofsAboveTheGroundGiveNoNote) {
  const Scenario urban = load_scenario_file(scenario_dir / "paper-urban.yaml");
  ASSERT_FALSE(urban.map.buildings.empty());
  for (const std::string& note : urban.notes) EXPECT_EQ(note.find("roof"), std::string::npos) << note;
}

TEST(ScenarioLoader, BeyondTenBuriedRoofsTheRestAreCounted) {
  std::string buildings = "  buildings:\n";
  for (int i = 0; i < 12; ++i) {
    buildings += "    - {x_m: " + std::to_string(300 + 40 * i) + ", y_m: 600, width_m: 20, depth_m: 20, height_m: 5}\n";
  }
  const Scenario s = load_scenario_text(slope_with(buildings), "inline.yaml");
  ASSERT_EQ(s.notes.size(), 11u);
  EXPECT_NE(s.notes[9].find("'building 9'"), std::string::npos) << s.notes[9];
  EXPECT_EQ(s.notes[10], "2 more buildings (12 in all) have their roof at or below the ground under them");
}

TEST(ScenarioLoader, ClearanceReasonNamesTheThreatField) {
  expect_error(tiny_with("  threats:\n    - {name: sam, x_m: 100, y_m: 100, alpha: 500, b: 1, c: 1, d: 1, n: 1}\n"),
               "start", "threat field");
}

TEST(ScenarioLoader, MutatedFilesGiveInputErrorsNeverCrashes) {
  // Every line deleted, and every value replaced by junk in turn: the loader either
  // accepts the result or names a field; no other exception, no crash.
  const std::string text = read_text(data_dir / "valid_every_field.yaml");
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto join_lines = [&](std::size_t skip, const std::string& replacement) {
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i) out += (i == skip ? replacement : lines[i]) + "\n";
    return out;
  };
  std::size_t rejected = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::size_t colon = line.find(": ");
    std::vector<std::string> variants{""};
    if (colon != std::string::npos) {
      for (const char* junk : {"-1e999", ".nan", "[]", "zzz"}) { variants.push_back(line.substr(0, colon + 2) + junk); }
    }
    for (const std::string& variant : variants) {
      try {
        load_scenario_text(join_lines(i, variant), "mutant.yaml");
      } catch (const InputError& e) {
        ++rejected;
        EXPECT_EQ(e.file(), "mutant.yaml");
      } catch (const std::exception& e) {
        ADD_FAILURE() << "line " << i + 1 << " -> '" << variant << "': " << e.what();
      }
    }
  }
  EXPECT_GT(rejected, lines.size());
}

TEST(ScenarioLoader, MissingFileIsAnInputError) {
  try {
    load_scenario_file(data_dir / "does-not-exist.yaml");
    FAIL();
  } catch (const InputError& e) { EXPECT_NE(e.reason().find("cannot open"), std::string::npos); }
}

}  // namespace
}  // namespace uavplan
