// Golden values (issue 31 item 2): the paper scenes' reference plans and seeded flights,
// pinned in tests/golden/<scene>.json and compared here in every build the tests run in.
// A change that moves them must rewrite the files (UAVPLAN_UPDATE_GOLDEN=1) and say why in
// its commit; docs/golden-values.md says what is pinned and with which tolerances. The
// Release build (-O3) and the sanitizer build (-O1) give the same bits (measured), so the
// flights are compared in both.
//
// The plan is the default global planner's (improved sparse A*) on what is known before
// take-off; each flight flies that plan through the scene's own pop-up event(s) with the
// default mission configuration, the "de" local replanner and a given seed, with budgets
// that never decide (as tests/sim/campaign_judged_test.cpp): every search stops on its
// node budget and DE on its own rules, so the values do not depend on the machine's speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "independent_judge.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Waypoints are compared within this, metres.
constexpr double waypoint_tolerance_m = 1e-6;
/// J, lengths, exposure and times: relative to the larger of the two values ...
constexpr double relative_tolerance = 1e-9;
/// ... and at least this (a zero exposure), in the value's unit.
constexpr double absolute_floor = 1e-9;
/// The track digest is stored in whole millimetres: two positions a hair apart can round
/// one millimetre apart, so one is allowed.
constexpr std::int64_t digest_tolerance_mm = 1;
/// The flown track is sampled this often for the digest, seconds (and at its end).
constexpr double digest_interval_s = 60.0;

struct Scene {
  const char* name;  ///< scenarios/<name>.yaml, tests/golden/<name>.json
  std::vector<std::uint64_t> seeds;
};

const Scene paper_mountain{"paper-mountain", {1, 2}};
const Scene paper_urban{"paper-urban", {1}};

fs::path golden_file(const Scene& scene) {
  return fs::path(UAVPLAN_SOURCE_DIR) / "tests" / "golden" / (std::string(scene.name) + ".json");
}

bool updating() {
  const char* v = std::getenv("UAVPLAN_UPDATE_GOLDEN");
  return v != nullptr && std::string_view(v) == "1";
}

/// The default mission (improved sparse A* + DE) with budgets that never decide.
MissionConfig golden_config(std::uint64_t seed) {
  MissionConfig c;
  c.global_planner = "improved-sparse-astar";
  c.local_replanner = "de";
  c.seed = seed;
  c.global_options.time_budget_s = 600.0;
  c.simulation.local_time_budget_s = 600.0;
  c.simulation.global_fallback_options.time_budget_s = 600.0;
  return c;
}

struct Planned {
  Scenario scenario;
  std::shared_ptr<const EquivalentDigitalMap> map;
  PlanResult reference;
};

/// The scene planned once per process (the flights fly this plan).
const Planned& planned(const Scene& scene) {
  static std::map<std::string, std::unique_ptr<Planned>> cache;
  std::unique_ptr<Planned>& slot = cache[scene.name];
  if (!slot) {
    slot = std::make_unique<Planned>();
    const std::string file = std::string(scene.name) + ".yaml";
    slot->scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / "scenarios" / file);
    slot->map = shared_planning_map(slot->scenario);
    slot->reference = plan_reference(slot->scenario, *slot->map, golden_config(1));
  }
  return *slot;
}

json point(const Vec3& p) { return json::array({p.x(), p.y(), p.z()}); }
std::int64_t millimetres(double v) { return static_cast<std::int64_t>(std::llround(v * 1000.0)); }

json plan_record(const PlanResult& plan) {
  json waypoints = json::array();
  for (const Vec3& p : plan.trajectory.points) waypoints.push_back(point(p));
  return {{"planner", golden_config(1).global_planner},
          {"status", std::string(to_string(plan.status))},
          {"feasible", plan.feasible()},
          {"violations", plan.verdict.violations.size()},
          {"J", plan.cost.total},
          {"length_m", plan.cost.length_m},
          {"exposure_m", plan.cost.exposure_m},
          {"waypoints", waypoints}};
}

json flight_record(const Scene& scene, std::uint64_t seed) {
  const Planned& p = planned(scene);
  const MissionRun run = fly_reference(p.scenario, *p.map, golden_config(seed), p.reference);
  if (!run.flight) return {{"seed", seed}, {"status", "not flown: no reference"}};
  const SimulationResult& r = *run.flight;
  std::size_t accepted = 0;
  for (const ReplanRecord& rec : r.replans) accepted += rec.accepted ? 1 : 0;
  json detections = json::array();
  for (const DetectionRecord& d : r.detections) {
    detections.push_back({{"name", d.name}, {"time_s", d.time_s}, {"action", std::string(to_string(d.action))}});
  }
  // Positions every digest_interval_s (the first sample at or after each multiple) and at
  // the end, in whole millimetres, with the sample's time.
  json t_s = json::array(), x_mm = json::array(), y_mm = json::array(), z_mm = json::array();
  const std::size_t n = r.flown.points.size();
  double next_t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = r.flown.extra(k, 0);
    if (t >= next_t - 1e-6 || k + 1 == n) {
      const Vec3& q = r.flown.points[k];
      t_s.push_back(t);
      x_mm.push_back(millimetres(q.x()));
      y_mm.push_back(millimetres(q.y()));
      z_mm.push_back(millimetres(q.z()));
      while (next_t <= t + 1e-6) next_t += digest_interval_s;
    }
  }
  const json track = {{"t_s", t_s}, {"x_mm", x_mm}, {"y_mm", y_mm}, {"z_mm", z_mm}};
  return {{"seed", seed},
          {"local_replanner", run.local_replanner},
          {"status", std::string(to_string(r.status))},
          {"flown_feasible", r.flown_verdict.feasible()},
          {"final_waypoints_feasible", r.final_waypoints_verdict.feasible()},
          {"final_waypoints", r.final_waypoints.size()},
          {"flight_time_s", r.flight_time_s},
          {"flown_length_m", r.flown_length_m},
          {"flown_J", r.flown_cost.total},
          {"flown_exposure_m", r.flown_cost.exposure_m},
          {"replans", r.replans.size()},
          {"replans_accepted", accepted},
          {"detections", detections},
          {"track_every_60_s", track}};
}

std::string flight_key(std::uint64_t seed) { return "seed-" + std::to_string(seed); }

json scene_record(const Scene& scene) {
  json flights = json::object();
  for (std::uint64_t seed : scene.seeds) flights[flight_key(seed)] = flight_record(scene, seed);
  return {{"scene", "scenarios/" + std::string(scene.name) + ".yaml"},
          {"about",
           "Golden values (docs/golden-values.md): written by `UAVPLAN_UPDATE_GOLDEN=1 ctest -R Golden` "
           "(tests/golden/golden_values_test.cpp); a commit that changes them says why."},
          {"reference_plan", plan_record(planned(scene).reference)},
          {"flights", flights}};
}

/// JSON with objects indented and arrays of scalars on one line (a waypoint a line), so
/// that a change reads as a short diff.
void format(const json& j, std::string& out, std::size_t indent) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += pad + json(it.key()).dump() + ": ";
      format(it.value(), out, indent + 2);
      out += std::next(it) == j.end() ? "\n" : ",\n";
    }
    out += std::string(indent, ' ') + "}";
    return;
  }
  const bool flat = std::none_of(j.begin(), j.end(), [](const json& e) { return e.is_structured(); });
  if (j.is_array() && !flat) {
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad;
      format(j[i], out, indent + 2);
      out += i + 1 == j.size() ? "\n" : ",\n";
    }
    out += std::string(indent, ' ') + "]";
    return;
  }
  if (j.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
    out += "]";
    return;
  }
  out += j.dump();
}

/// The largest deviation found per tolerance class, printed so that the tolerances can be
/// measured across builds.
struct Deviations {
  double waypoint_m = 0.0;
  double relative = 0.0;
  std::int64_t digest_mm = 0;
  std::vector<std::string> mismatches;
};

/// Compares `now` against `golden` recursively. The tolerance of a number is chosen by
/// the nearest enclosing object key: waypoints absolutely, the digest by its unit,
/// integers exactly, any other number relatively.
void compare(const json& golden, const json& now, const std::string& where, const std::string& key, Deviations& d) {
  auto mismatch = [&](const std::string& what) {
    d.mismatches.push_back(where + ": golden " + golden.dump() + ", now " + now.dump() + " (" + what + ")");
  };
  if (golden.is_object()) {
    if (!now.is_object()) return mismatch("not an object");
    for (auto it = golden.begin(); it != golden.end(); ++it) {
      if (!now.contains(it.key())) {
        d.mismatches.push_back(where + "." + it.key() + ": in the golden file, not in the result");
        continue;
      }
      compare(it.value(), now.at(it.key()), where + "." + it.key(), it.key(), d);
    }
    for (auto it = now.begin(); it != now.end(); ++it) {
      if (!golden.contains(it.key())) {
        d.mismatches.push_back(where + "." + it.key() + ": in the result, not in the golden file");
      }
    }
    return;
  }
  if (golden.is_array()) {
    if (!now.is_array() || now.size() != golden.size()) return mismatch("array size");
    for (std::size_t i = 0; i < golden.size(); ++i) {
      compare(golden[i], now[i], where + "[" + std::to_string(i) + "]", key, d);
    }
    return;
  }
  if (golden.is_number_integer() && now.is_number_integer()) {
    const std::int64_t g = golden.get<std::int64_t>(), v = now.get<std::int64_t>();
    if (key.ends_with("_mm")) {
      d.digest_mm = std::max(d.digest_mm, std::abs(g - v));
      if (std::abs(g - v) > digest_tolerance_mm) mismatch("tolerance 1 mm");
    } else if (g != v) {
      mismatch("exact");
    }
    return;
  }
  if (golden.is_number() && now.is_number()) {
    const double g = golden.get<double>(), v = now.get<double>();
    const double diff = std::abs(g - v);
    if (key == "waypoints") {
      d.waypoint_m = std::max(d.waypoint_m, diff);
      if (!(diff <= waypoint_tolerance_m)) mismatch("tolerance " + std::to_string(waypoint_tolerance_m) + " m");
    } else {
      const double scale = std::max(std::abs(g), std::abs(v));
      if (scale > 0.0) d.relative = std::max(d.relative, diff / scale);
      if (!(diff <= std::max(relative_tolerance * scale, absolute_floor))) mismatch("relative tolerance 1e-9");
    }
    return;
  }
  if (golden != now) mismatch("exact");
}

json read_golden(const Scene& scene) {
  std::ifstream in(golden_file(scene));
  if (!in) return json();
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

/// Rewrites the scene's file (every test of the scene writes the same content, each to a
/// temporary of its own renamed over the file) and fails: a run that regenerates never
/// passes.
void rewrite(const Scene& scene) {
  std::string text;
  format(scene_record(scene), text, 0);
  write_file_atomically(golden_file(scene), text + "\n");
  FAIL() << "UAVPLAN_UPDATE_GOLDEN=1: rewrote " << golden_file(scene).string()
         << " instead of comparing; review the diff, run the tests without the variable, and say in the "
            "commit why the values moved";
}

void expect_matches(const Scene& scene, const char* part, const json& now) {
  const json golden = read_golden(scene);
  ASSERT_TRUE(golden.is_object()) << golden_file(scene).string()
                                  << " is missing or not JSON: write it with UAVPLAN_UPDATE_GOLDEN=1";
  const json::json_pointer pointer(part);
  ASSERT_TRUE(golden.contains(pointer)) << golden_file(scene).string() << " has no " << part
                                        << ": rewrite it with UAVPLAN_UPDATE_GOLDEN=1";
  Deviations d;
  compare(golden.at(pointer), now, part, "", d);
  std::printf("%s %s: largest deviation %.3g m (waypoints), %.3g relative, %lld mm (track digest)\n", scene.name, part,
              d.waypoint_m, d.relative, static_cast<long long>(d.digest_mm));
  std::string all;
  for (const std::string& m : d.mismatches) all += "\n  " + m;
  EXPECT_TRUE(d.mismatches.empty()) << d.mismatches.size() << " golden values of " << golden_file(scene).string()
                                    << " moved (if the change is intended: UAVPLAN_UPDATE_GOLDEN=1, and say why "
                                       "in the commit):"
                                    << all;
}

void check_plan(const Scene& scene) {
  if (updating()) return rewrite(scene);
  const PlanResult& plan = planned(scene).reference;
  EXPECT_TRUE(plan.feasible()) << plan.reason;
  expect_matches(scene, "/reference_plan", plan_record(plan));
}

/// The pinned flight reaches the goal and is safe by tests/support's independent judge
/// (its own arithmetic, never the validator), so that a pin moves only with a flight that
/// stays safe; in both modes, rewriting too.
void expect_judged_safe(const Scene& scene, std::uint64_t seed) {
  const Planned& p = planned(scene);
  const MissionRun run = fly_reference(p.scenario, *p.map, golden_config(seed), p.reference);
  ASSERT_TRUE(run.flight.has_value());
  const SimulationResult& r = *run.flight;
  EXPECT_EQ(r.status, MissionStatus::GoalReached) << r.reason;
  std::vector<double> t;
  for (std::size_t k = 0; k < r.flown.points.size(); ++k) t.push_back(r.flown.extra(k, 0));
  const test_support::JudgeReport judged =
      test_support::judge_independently(p.scenario, r.flown.points, t, r.max_range_m);
  EXPECT_TRUE(judged.safe(0.5)) << judged.describe(0.5);
  EXPECT_GT(judged.length_m, 0.0);  // a track was judged
}

void check_flight(const Scene& scene, std::uint64_t seed) {
  expect_judged_safe(scene, seed);
  if (updating()) return rewrite(scene);
  expect_matches(scene, ("/flights/" + flight_key(seed)).c_str(), flight_record(scene, seed));
}

TEST(GoldenPaperMountain, ReferencePlan) { check_plan(paper_mountain); }
TEST(GoldenPaperMountain, FlightSeed1) { check_flight(paper_mountain, 1); }
TEST(GoldenPaperMountain, FlightSeed2) { check_flight(paper_mountain, 2); }
TEST(GoldenPaperUrban, ReferencePlan) { check_plan(paper_urban); }
TEST(GoldenPaperUrban, FlightSeed1) { check_flight(paper_urban, 1); }

}  // namespace
}  // namespace uavplan
