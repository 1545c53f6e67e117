// Runs the built `uavplan` program as a user would and checks exit codes and messages.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path data_dir = UAVPLAN_TEST_DATA_DIR;
const fs::path source_dir = UAVPLAN_SOURCE_DIR;

using uavplan::cli_test::CliRun;
using uavplan::cli_test::contains;
using uavplan::cli_test::fresh_dir;
using uavplan::cli_test::quoted;
using uavplan::cli_test::run;
using uavplan::cli_test::slurp;

std::string data(const std::string& name) { return quoted((data_dir / name).string()); }

TEST(CliBasics, HelpAndVersion) {
  const CliRun help = run("--help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_TRUE(contains(help.output, "validate")) << help.output;
  EXPECT_TRUE(contains(help.output, "check")) << help.output;
  // In the order of a user's work (issue 32).
  const std::vector<std::string> order{"validate", "plan", "run",  "campaign", "check",
                                       "export",   "map",  "plot", "compare",  "bench"};
  std::size_t at = 0;
  for (const std::string& name : order) {
    const std::size_t found = help.output.find("\n  " + name + " ", at);
    ASSERT_NE(found, std::string::npos) << name << " not after the one before it in:\n" << help.output;
    at = found + 1;
  }
  const CliRun version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(contains(version.output, "uavplan ")) << version.output;
}

TEST(CliValidate, BuiltInSceneWhenOmittedOrDash) {
  for (const std::string args : {"validate", "validate -"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "paper-mountain (<built-in paper-mountain>)")) << r.output;
    EXPECT_TRUE(contains(r.output, "7 peaks")) << r.output;
    EXPECT_TRUE(contains(r.output, "grid 501 x 301")) << r.output;
    EXPECT_TRUE(contains(r.output, "direct flight:     infeasible")) << r.output;
    EXPECT_TRUE(contains(r.output, "pop-up-threat")) << r.output;
    EXPECT_TRUE(contains(r.output, "scenario OK")) << r.output;
  }
}

TEST(CliValidate, ShippedUrbanScene) {
  const CliRun r = run("validate " + quoted((source_dir / "scenarios" / "paper-urban.yaml").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "paper-urban")) << r.output;
  EXPECT_TRUE(contains(r.output, "broadcast")) << r.output;
}

TEST(CliValidate, AMapBuiltWhereReadPastItsBudgetBuiltWholeIsRefusedNamingTheBudget) {
  // validate reads every node: on a map built where read it would build the map whole.
  const fs::path dir = fresh_dir("validate-budget");
  fs::create_directories(dir);
  std::string text = slurp(source_dir / "scenarios" / "paper-mountain.yaml");
  const std::size_t at = text.find("  resolution_m:");
  ASSERT_NE(at, std::string::npos);
  const auto write_with_budget = [&](const std::string& mb) {
    std::string t = text;
    t.insert(at, "  floor_build: on_demand\n  memory_budget_mb: " + mb + "\n");
    const fs::path path = dir / ("mountain-" + mb + ".yaml");
    std::ofstream(path) << t;
    return path;
  };
  const fs::path tight = write_with_budget("1");
  const CliRun refused = run("validate " + quoted(tight.string()));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_TRUE(contains(refused.err, tight.string())) << refused.err;
  EXPECT_TRUE(contains(refused.err, "map.memory_budget_mb")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "uavplan validate")) << refused.err;
  const CliRun accepted = run("validate " + quoted(write_with_budget("64").string()));
  EXPECT_EQ(accepted.exit_code, 0) << accepted.output;
  EXPECT_TRUE(contains(accepted.output, "paper-mountain")) << accepted.output;
  fs::remove_all(dir);
}

TEST(CliValidate, MalformedScenarioExitsTwoNamingFileAndField) {
  const fs::path bad = source_dir / "tests" / "io" / "data" / "bad_nan_peak_height.yaml";
  const CliRun r = run("validate " + quoted(bad.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, bad.string())) << r.output;
  EXPECT_TRUE(contains(r.output, "field 'map.peaks[0].height_m'")) << r.output;
  EXPECT_TRUE(contains(r.output, "finite")) << r.output;
}

TEST(CliValidate, MissingScenarioExitsTwo) {
  const CliRun r = run("validate " + data("no-such-scenario.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "no-such-scenario.yaml")) << r.output;
}

// Bad input: one line on stderr that starts with the program's name and names the file;
// nothing on stdout, so a script that reads stdout never takes an error for a result.
void expect_one_error_line_naming(const CliRun& r, const std::string& file) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.out, "") << "stdout of a bad-input run:\n" << r.out;
  EXPECT_EQ(r.err.rfind("uavplan: error: ", 0), 0u) << r.err;
  EXPECT_TRUE(contains(r.err, file)) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
}

TEST(CliStreams, AMissingScenarioIsReportedOnStderrOnly) {
  const std::string missing = (data_dir / "no-such-scenario.yaml").string();
  const fs::path never = fs::temp_directory_path() / ("uavplan-cli-streams-" + std::to_string(::getpid()));
  expect_one_error_line_naming(run("validate " + quoted(missing)), missing);
  for (const std::string command : {"plan ", "run "}) {
    SCOPED_TRACE(command);
    expect_one_error_line_naming(run(command + quoted(missing) + " --out " + quoted(never.string())), missing);
    EXPECT_FALSE(fs::exists(never));
  }
}

TEST(CliStreams, AMalformedYamlScenarioIsReportedOnStderrOnly) {
  const fs::path bad = source_dir / "tests" / "io" / "data" / "bad_yaml_syntax_error.yaml";
  ASSERT_TRUE(fs::is_regular_file(bad));
  expect_one_error_line_naming(run("validate " + quoted(bad.string())), bad.string());
  expect_one_error_line_naming(run("check " + quoted(bad.string()) + " " + data("feasible.csv")), bad.string());
}

TEST(CliValidate, SelfCrossingZoneRingExitsTwoSayingWhereItCrosses) {
  // Finding M1a (issue 36): a square listed twice, the goal inside it, used to validate.
  const fs::path m1a =
      fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings" / "M1a-doubled-ring-goal-inside-accepted.yaml";
  ASSERT_TRUE(fs::is_regular_file(m1a)) << m1a;
  const CliRun r = run("validate " + quoted(m1a.string()));
  expect_one_error_line_naming(r, m1a.string());
  EXPECT_TRUE(contains(r.err,
                       "field 'map.no_fly_zones[0].polygon': the ring crosses or overlaps itself: edge 0 "
                       "(8000, 3000)-(12000, 3000) meets edge 3 (8000, 7000)-(8000, 3000) at (8000, 3000) m"))
      << r.err;
}

TEST(CliValidate, NamesEachBuildingWhoseRoofIsUnderTheGround) {
  // Finding M4 (issue 36): 70 m roofs meant above the ground, read above the datum, on
  // slopes 700-880 m high; validate used to say nothing. It still accepts the scenario.
  const fs::path m4 =
      fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings" / "M4-roofs-under-the-ground-no-warning.yaml";
  ASSERT_TRUE(fs::is_regular_file(m4)) << m4;
  const CliRun r = run("validate " + quoted(m4.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.out, "scenario OK")) << r.out;
  const char* names[] = {"hill-20", "hill-21", "hill-23", "hill-24", "hill-25",
                         "hill-26", "hill-29", "hill-30", "hill-34", "hill-35"};
  for (std::size_t i = 0; i < std::size(names); ++i) {
    EXPECT_TRUE(contains(r.out, "note:              building '" + std::string(names[i]) + "' (map.buildings[" +
                                    std::to_string(i) +
                                    "]): its roof, 70 m above the datum, is at or below "
                                    "the ground under its footprint, which reaches "))
        << names[i] << "\n"
        << r.out;
  }
  EXPECT_TRUE(contains(r.out, "building heights are measured above the datum")) << r.out;
  // The ground that buries hill-20, to the decimetre (eqs. 8-9 under its 300 m box).
  EXPECT_TRUE(contains(r.out, "which reaches 857.3 m at (23272, 1557.4) m")) << r.out;
}

TEST(CliStreams, ABadTrajectoryFileIsReportedOnStderrOnly) {
  expect_one_error_line_naming(run("check " + data("flat-box.yaml") + " " + data("nan_value.csv")),
                               (data_dir / "nan_value.csv").string());
}

TEST(CliStreams, AResultGoesToStdoutAndLeavesStderrEmpty) {
  const CliRun r = run("check " + data("flat-box.yaml") + " " + data("feasible.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.out, "verdict:       FEASIBLE")) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST(CliCheck, FeasibleTrajectoryExitsZero) {
  const CliRun r = run("check " + data("flat-box.yaml") + " " + data("feasible.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "verdict:       FEASIBLE")) << r.output;
  EXPECT_TRUE(contains(r.output, "length:        8000.0 m")) << r.output;
}

TEST(CliCheck, EachBrokenConstraintExitsOneAndIsListed) {
  struct Case {
    const char* csv;
    const char* kind;
    const char* detail;
  };
  for (const Case& c : {Case{"sharp_turn.csv", "turn, at waypoint 1", "deg limit by 75.00 deg"},
                        Case{"through_building.csv", "clearance, segment 0", "m short of the required clearance"},
                        Case{"through_no_fly_zone.csv", "no_fly_zone, segment 0", "m flown inside a no-fly zone"}}) {
    const CliRun r = run("check " + data("flat-box.yaml") + " " + data(c.csv));
    EXPECT_EQ(r.exit_code, 1) << c.csv << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "verdict:       INFEASIBLE")) << r.output;
    EXPECT_TRUE(contains(r.output, c.kind)) << c.csv << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.detail)) << c.csv << "\n" << r.output;
  }
}

TEST(CliCheck, HugeNumbersPrintWithAnExponentNotCutOff) {
  // Finding F6 (issue 28): a waypoint at z = 1e308 printed as a 63-digit number, the 309
  // digits of %.1f cut at the formatter's buffer.
  const fs::path findings = fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings";
  const CliRun r = run("check " + quoted((findings / "F5-paper-urban.yaml").string()) + " " +
                       quoted((findings / "F6-t_big.csv").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.out, "length:        1e+308 m (l_max 6978.1 m)")) << r.out;
  EXPECT_TRUE(contains(r.out, "cost:          J 1e+308 (length 1e+308 m, exposure 0.0 m)")) << r.out;
  EXPECT_TRUE(contains(r.out, "at (700.0, 420.0, 1e+308) m: 1e+308 m above the ceiling")) << r.out;
  EXPECT_TRUE(contains(r.out, "path is 1e+308 m longer than l_max")) << r.out;
  // No number of more than ten digits anywhere.
  std::size_t run_of_digits = 0, longest = 0;
  for (const char c : r.out) {
    run_of_digits = std::isdigit(static_cast<unsigned char>(c)) ? run_of_digits + 1 : 0;
    longest = std::max(longest, run_of_digits);
  }
  EXPECT_LE(longest, 10u) << r.out;
}

TEST(CliCheck, AFlownTrackIsCheckedAgainstTheVehiclesDynamicsAndReportedWhereItBreaks) {
  // Findings C1-C4 (issue 30): each reported as what it is, at the right place.
  const fs::path findings = fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings";
  const std::string scene = quoted((findings / "C-flat.yaml").string()) + " ";
  const auto check = [&](const char* file) { return run("check " + scene + quoted((findings / file).string())); };
  const CliRun c1 = check("C1-flown-instant-90-degree-corner.csv");
  EXPECT_EQ(c1.exit_code, 1) << c1.output;
  EXPECT_TRUE(contains(c1.out, "1. turn_rate, segment 1, at (2000.0, 1000.0, 400.0) m")) << c1.out;
  const CliRun c2 = check("C2-flown-133x-speed.csv");
  EXPECT_EQ(c2.exit_code, 1) << c2.output;
  EXPECT_TRUE(contains(c2.out, "1. speed, segment 1")) << c2.out;
  const CliRun c3 = check("C3-flown-time-backwards.csv");
  EXPECT_EQ(c3.exit_code, 1) << c3.output;
  EXPECT_TRUE(contains(c3.out, "1. time_order, segment 1")) << c3.out;
  EXPECT_TRUE(contains(c3.out, "5.000 s back")) << c3.out;
  const CliRun c4 = check("C4-out-of-bounds-reported-inside.csv");
  EXPECT_EQ(c4.exit_code, 1) << c4.output;
  EXPECT_TRUE(contains(c4.out, "out_of_bounds, segment 0, at (1000.0, -0.0, 400.0) m: 0.5 m outside")) << c4.out;
  // --plan needs a flown track.
  const CliRun plan_only = run("check " + scene + quoted((findings / "P1-straight-line.csv").string()) +
                               " --model plan --plan " + quoted((findings / "P1-straight-line.csv").string()));
  EXPECT_EQ(plan_only.exit_code, 2) << plan_only.output;
  EXPECT_TRUE(contains(plan_only.err, "--plan")) << plan_only.err;
}

TEST(CliCheck, ATrackBreakingALimitEverywhereIsSummarisedNotListedInFull) {
  // Issue 30 item 5: a zig-zag of 20,000 samples, a turn violation at nearly every one.
  const fs::path dir = fresh_dir("check-many");
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "zigzag.csv");
    csv << "x,y,z\n";
    for (int i = 0; i < 20000; ++i) csv << 1000 + i * 0.2 << "," << 3000 + (i % 2 ? 5 : -5) << ",400\n";
  }
  const fs::path findings = fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings";
  const std::string base = "check " + quoted((findings / "C-flat.yaml").string()) + " " +
                           quoted((dir / "zigzag.csv").string()) + " --model flown --json " +
                           quoted((dir / "v.json").string());
  const CliRun r = run(base);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.out, "  20. turn")) << r.out;
  EXPECT_FALSE(contains(r.out, "  21. ")) << r.out;
  EXPECT_TRUE(contains(r.out, "more (") && contains(r.out, "--all-violations lists every one")) << r.out;
  const auto doc = nlohmann::json::parse(slurp(dir / "v.json"));
  const std::size_t count = doc["verdict"]["violation_count"].get<std::size_t>();
  EXPECT_GT(count, 19000u);
  EXPECT_EQ(doc["verdict"]["violations"].size(), 1000u);
  std::size_t by_kind = 0;
  for (const auto& [kind, n] : doc["verdict"]["violations_by_kind"].items()) by_kind += n.get<std::size_t>();
  EXPECT_EQ(by_kind, count);
  const CliRun all = run(base + " --all-violations");
  const auto every = nlohmann::json::parse(slurp(dir / "v.json"));
  EXPECT_EQ(every["verdict"]["violations"].size(), count);
  EXPECT_TRUE(contains(all.out, "  21. ")) << all.out.substr(0, 2000);
  fs::remove_all(dir);
}

TEST(CliCheck, BadTrajectoryFilesExitTwo) {
  for (const char* csv : {"bad_header.csv", "nan_value.csv", "no-such-trajectory.csv"}) {
    const CliRun r = run("check " + data("flat-box.yaml") + " " + data(csv));
    EXPECT_EQ(r.exit_code, 2) << csv << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, csv)) << r.output;
  }
  const CliRun nan = run("check " + data("flat-box.yaml") + " " + data("nan_value.csv"));
  EXPECT_TRUE(contains(nan.output, "line 3, column y")) << nan.output;
}

TEST(CliCheck, BadScenarioExitsTwo) {
  const fs::path bad = source_dir / "tests" / "io" / "data" / "bad_start_outside_map.yaml";
  const CliRun r = run("check " + quoted(bad.string()) + " " + data("feasible.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "field 'start'")) << r.output;
}

TEST(CliCheck, BuiltInSceneWithOneArgumentOrDash) {
  for (const std::string prefix : {"check ", "check - "}) {
    const CliRun r = run(prefix + data("mountain_straight_line.csv"));
    EXPECT_EQ(r.exit_code, 1) << prefix << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "<built-in paper-mountain>")) << r.output;
    EXPECT_TRUE(contains(r.output, "clearance")) << r.output;
  }
}

TEST(CliCheck, WithEventsJudgesAgainstTheMapAfterThePopUps) {
  // Clear of the static map, straight through the pop-up threat of the built-in scene.
  const CliRun before = run("check " + data("mountain_through_pop_up.csv"));
  EXPECT_EQ(before.exit_code, 0) << before.output;
  const CliRun after = run("check " + data("mountain_through_pop_up.csv") + " --with-events");
  EXPECT_EQ(after.exit_code, 1) << after.output;
  EXPECT_TRUE(contains(after.output, "with every pop-up event fused in")) << after.output;
  EXPECT_TRUE(contains(after.output, "clearance")) << after.output;
}

TEST(CliCheck, MissingArgumentsIsAUsageError) {
  const CliRun r = run("check");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // bad input, never mistaken for an infeasible verdict
}

TEST(CliCheck, JsonReportIsWritten) {
  const fs::path dir = fs::temp_directory_path() / "uavplan_cli_check_json";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path good = dir / "good.json";
  const fs::path bad = dir / "bad.json";
  EXPECT_EQ(
      run("check " + data("flat-box.yaml") + " " + data("feasible.csv") + " --json " + quoted(good.string())).exit_code,
      0);
  EXPECT_EQ(
      run("check " + data("flat-box.yaml") + " " + data("through_no_fly_zone.csv") + " --json " + quoted(bad.string()))
          .exit_code,
      1);
  const nlohmann::json g = nlohmann::json::parse(std::ifstream(good));
  EXPECT_EQ(g.at("verdict").at("feasible"), true);
  EXPECT_EQ(g.at("waypoints"), 3);
  EXPECT_DOUBLE_EQ(g.at("cost").at("length_m").get<double>(), 8000.0);
  const nlohmann::json b = nlohmann::json::parse(std::ifstream(bad));
  EXPECT_EQ(b.at("verdict").at("feasible"), false);
  EXPECT_EQ(b.at("verdict").at("violations").at(0).at("kind"), "no_fly_zone");
  // Writing into a missing directory fails without leaving anything behind.
  const CliRun missing = run("check " + data("flat-box.yaml") + " " + data("feasible.csv") + " --json " +
                             quoted((dir / "missing" / "x.json").string()));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;  // an output path that cannot be written
  EXPECT_TRUE(contains(missing.output, (dir / "missing" / "x.json").string())) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

}  // namespace
