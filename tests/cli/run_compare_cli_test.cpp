// Runs `uavplan run` and `uavplan compare` as a user would, on a small fast scene.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path scene = fs::path(UAVPLAN_SOURCE_DIR) / "tests/sim/data/small-pop-up.yaml";

using uavplan::cli_test::CliRun;
using uavplan::cli_test::contains;
using uavplan::cli_test::fresh_dir;
using uavplan::cli_test::quoted;
using uavplan::cli_test::run;
using uavplan::cli_test::slurp;

TEST(CliRun, WritesTheWholeRunDirectoryAndAvoidsThePopUp) {
  const fs::path dir = fresh_dir("run");
  const CliRun r = run("run " + quoted(scene.string()) + " --seed 3 --out " + quoted(dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("SUCCESS"), std::string::npos) << r.output;
  for (const char* f : {"reference.csv", "waypoints.csv", "path.csv", "trajectory.csv", "events.json", "metrics.json",
                        "scenario.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  }
  EXPECT_EQ(slurp(dir / "scenario.yaml"), slurp(scene));
  EXPECT_EQ(slurp(dir / "trajectory.csv").substr(0, 40).rfind("x,y,z,t,yaw,pitch", 0), 0u);

  const auto metrics = nlohmann::json::parse(slurp(dir / "metrics.json"));
  EXPECT_EQ(metrics["seed"], 3);
  EXPECT_EQ(metrics["global_planner"], "improved-sparse-astar");
  EXPECT_EQ(metrics["local_replanner"], "de");
  EXPECT_TRUE(metrics["success"].get<bool>());
  EXPECT_TRUE(metrics["flight"]["flown"]["verdict"]["feasible"].get<bool>());
  EXPECT_EQ(metrics["flight"]["status"], "goal-reached");
  EXPECT_TRUE(metrics["global"].contains("verdict"));
  EXPECT_GE(metrics["flight"]["replanning"]["accepted"].get<int>(), 1);

  const auto events = nlohmann::json::parse(slurp(dir / "events.json"));
  ASSERT_EQ(events["detections"].size(), 1u);
  EXPECT_GT(events["detections"][0]["time_s"].get<double>(), 0.0);
  ASSERT_GE(events["replans"].size(), 1u);
  EXPECT_TRUE(events["replans"][0]["accepted"].get<bool>());
  EXPECT_EQ(events["replans"][0]["causes"][0], "pop-up");
  fs::remove_all(dir);
}

// The paper's DE flies the paper's mountain: the flight's result and verdict are printed
// and written, and every local call was the paper's DE (no stall stop of ours), its
// detour certified or, if not, the reason said.
TEST(CliRun, ThePapersDeFliesThePaperMountain) {
  const fs::path dir = fresh_dir("run-de-paper");
  const CliRun r = run("run - --local de-paper --out " + quoted(dir.string()));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 4) << r.output;
  EXPECT_TRUE(contains(r.output, "local de-paper")) << r.output;
  EXPECT_TRUE(contains(r.output, "verdict   flown path")) << r.output;
  EXPECT_TRUE(contains(r.output, "result    ")) << r.output;
  const auto metrics = nlohmann::json::parse(slurp(dir / "metrics.json"));
  EXPECT_EQ(metrics["local_replanner"], "de-paper");
  EXPECT_EQ(r.exit_code == 0, metrics["success"].get<bool>());
  EXPECT_EQ(contains(r.output, "SUCCESS"), metrics["success"].get<bool>());
  const auto events = nlohmann::json::parse(slurp(dir / "events.json"));
  ASSERT_GE(events["replans"].size(), 1u);
  std::size_t local_calls = 0;
  for (const auto& event : events["replans"]) {
    for (const auto& attempt : event["attempts"]) {
      if (attempt["global"].get<bool>()) continue;
      ++local_calls;
      EXPECT_EQ(attempt["planner"], "de-paper");
      EXPECT_NE(attempt["stop_reason"], "stalled");
      if (attempt["status"] != "success") {
        EXPECT_TRUE(contains(attempt["reason"].get<std::string>(), "no feasible detour"));
      }
    }
  }
  EXPECT_GE(local_calls, 1u);
  fs::remove_all(dir);
}

TEST(CliRun, TheSameSeedWritesTheSameFilesByteForByte) {
  // A cap that never decides: DE stops on stall or convergence (on the mountain's detour
  // since sensing by the reach, 100-280 ms on a loaded machine, too near the default 1 s
  // to keep the outcome off the clock), so the same seed flies the same detour whatever
  // the machine's load.
  const std::string budget = " --local-budget 60";
  const fs::path a = fresh_dir("seed-a");
  const fs::path b = fresh_dir("seed-b");
  for (const fs::path& dir : {a, b}) {
    const CliRun r = run("run --seed 5" + budget + " --out " + quoted(dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  for (const char* file : {"trajectory.csv", "waypoints.csv", "reference.csv", "path.csv"}) {
    SCOPED_TRACE(file);
    const std::string first = slurp(a / file);
    ASSERT_FALSE(first.empty());
    EXPECT_TRUE(first == slurp(b / file)) << "two runs with --seed 5 wrote different " << file;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(CliRun, WithoutReplanningTheMissionFailsWithExitOne) {
  const fs::path dir = fresh_dir("none");
  const CliRun r = run("run " + quoted(scene.string()) + " --local none --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto metrics = nlohmann::json::parse(slurp(dir / "metrics.json"));
  EXPECT_FALSE(metrics["success"].get<bool>());
  fs::remove_all(dir);
}

TEST(CliRun, ExitsZeroAtTheGoalFourBackAtTheStartOneStrandedHolding) {
  // SPEC §8.1's exit codes of a flight (issue 31 item 8). F4: the goal closed, the vehicle
  // comes back along the way it came: safe without the goal, 4.
  const fs::path findings = fs::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings";
  const fs::path back = fresh_dir("exit-back");
  const CliRun r = run("run " + quoted((findings / "F4-mountain-no-way-back-claimed.yaml").string()) + " --out " +
                       quoted(back.string()));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(contains(r.out, "returned-to-start")) << r.out;
  EXPECT_TRUE(contains(r.out, "SAFE WITHOUT THE GOAL (exit 4)")) << r.out;
  // The same with the start closed too once the vehicle is far from it: it can only hold
  // until its range is spent, 1.
  std::string text = slurp(findings / "F4-mountain-no-way-back-claimed.yaml");
  const std::string closed =
      "- name: start-closed\n  appear_time_s: 200\n  detection: broadcast\n  no_fly_zone:\n"
      "    circle: {x_m: 2000, y_m: 2000, radius_m: 1500}\n";
  const std::size_t events = text.find("events:\n");
  ASSERT_NE(events, std::string::npos);
  text.insert(events + 8, closed);
  const fs::path stranded = fresh_dir("exit-stranded");
  fs::create_directories(stranded);
  std::ofstream(stranded / "scenario.yaml") << text;
  const CliRun s =
      run("run " + quoted((stranded / "scenario.yaml").string()) + " --out " + quoted((stranded / "out").string()));
  EXPECT_EQ(s.exit_code, 1) << s.output;
  EXPECT_TRUE(contains(s.out, "holding")) << s.out;
  // At the goal: 0 (the other tests of this file).
  fs::remove_all(back);
  fs::remove_all(stranded);
}

TEST(CliRun, BadInputExitsTwoWithAClearMessage) {
  const fs::path dir = fresh_dir("bad");
  CliRun r = run("run " + quoted(scene.string()) + " --local genetic --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--local"), std::string::npos) << r.output;
  r = run("run /nonexistent/scene.yaml --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run("run " + quoted(scene.string()) + " --time-step -1 --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // A step so small that simulated time would never reach the goal is refused, not flown.
  r = run("run " + quoted(scene.string()) + " --time-step 1e-300 --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* budget : {"-1", "nan", "1e9"}) {
    r = run("run " + quoted(scene.string()) + " --decision-budget " + budget + " --out " + quoted(dir.string()));
    EXPECT_EQ(r.exit_code, 2) << budget << "\n" << r.output;
    EXPECT_NE(r.output.find("--decision-budget"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "metrics.json"));
  fs::remove_all(dir);
}

// B-paper is the paper's own method, so its row carries the paper's Table 2 figures, and
// how often its replans were certified; B (ours) has no paper figures.
TEST(CliCompare, PrintsThePapersDeBesideOurs) {
  const fs::path dir = fresh_dir("compare-paper");
  // A tight cap: the paper's DE runs to its 20,000 generations or the clock.
  const CliRun r =
      run("compare " + quoted(scene.string()) + " --seeds 2 --local-budget 0.2 --out " + quoted(dir.string()));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  std::string b_paper_line;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    // The table's row, not the progress lines ("  scene / method / seed k: ok").
    if (line.find("B-paper: improved sparse A* + the paper's DE") != std::string::npos && line.rfind("  ", 0) != 0) {
      b_paper_line = line;
    }
  }
  ASSERT_FALSE(b_paper_line.empty()) << r.output;
  EXPECT_NE(b_paper_line.find("22.78 / 156.52 / 201.44"), std::string::npos) << b_paper_line;
  EXPECT_NE(r.output.find("certified"), std::string::npos);
  EXPECT_NE(r.output.find("paper s / km / J"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "compare.json"));
  EXPECT_EQ(j["seeds"], 2);
  ASSERT_EQ(j["rows"].size(), 3u);
  const auto& paper = j["rows"][1];
  EXPECT_EQ(paper["local_replanner"], "de-paper");
  EXPECT_EQ(paper["paper_table2"]["overall_cost"], 201.44);
  EXPECT_TRUE(j["rows"][2]["paper_table2"].is_null());
  // Every local call is counted, certified or not, and each one is the paper's DE.
  std::size_t calls = 0;
  for (const auto& flight : paper["runs"]) {
    for (const auto& event : flight["events"]["replans"]) {
      for (const auto& attempt : event["attempts"]) {
        if (attempt["global"].get<bool>()) continue;
        EXPECT_EQ(attempt["planner"], "de-paper");
        EXPECT_NE(attempt["stop_reason"], "stalled");  // the paper has no stall stop
        ++calls;
      }
    }
  }
  EXPECT_GE(calls, 2u);
  EXPECT_EQ(paper["local_calls"].get<std::size_t>(), calls);
  EXPECT_LE(paper["local_certified"].get<std::size_t>(), calls);
  fs::remove_all(dir);
}

TEST(CliCompare, WritesTableTwoFiles) {
  const fs::path dir = fresh_dir("compare");
  const CliRun r =
      run("compare " + quoted(scene.string()) + " --seeds 2 --local-budget 1 --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::is_regular_file(dir / "compare.json")) << r.output;
  ASSERT_TRUE(fs::is_regular_file(dir / "compare.md"));
  const auto j = nlohmann::json::parse(slurp(dir / "compare.json"));
  ASSERT_EQ(j["rows"].size(), 3u);  // methods A, B-paper and B on the one scene
  for (const auto& row : j["rows"]) {
    EXPECT_EQ(row["runs"].size(), 2u);
    EXPECT_EQ(row["flown_feasible"], 2);
    EXPECT_GT(row["final_length_m"]["mean"].get<double>(), 12100.0);  // a detour
  }
  EXPECT_EQ(j["rows"][0]["global_planner"], "sparse-astar");
  EXPECT_EQ(j["rows"][1]["local_replanner"], "de-paper");
  EXPECT_EQ(j["rows"][2]["local_replanner"], "de");
  EXPECT_NE(slurp(dir / "compare.md").find("| scene |"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliCampaign, ClassifiesEveryFlightAndWritesItsTable) {
  const fs::path dir = fresh_dir("campaign");
  const CliRun r = run("campaign " + quoted(scene.string()) + " --events 4 --seed 2 --out " + quoted(dir.string()));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  const auto doc = nlohmann::json::parse(slurp(dir / "campaign.json"));
  ASSERT_EQ(doc["flights"].size(), 8u);  // 4 events x 2 methods
  std::size_t unsafe = 0;
  double slowest_call = 0.0, slowest_decision = 0.0;
  for (const auto& f : doc["flights"]) {
    const std::string outcome = f["outcome"];
    EXPECT_TRUE(outcome == "safe" || outcome == "unavoidable" || outcome == "unsafe") << outcome;
    unsafe += outcome == "unsafe";
    // Only a flown track the validator accepts counts as safe.
    if (outcome == "safe") { EXPECT_EQ(f["flown_violations"], 0) << f.dump(); }
    // One call of the local replanner is part of one decision (a replan from inside the
    // threat makes no call: both are 0 then).
    EXPECT_LE(f["local_attempt_max_s"].get<double>(), f["replan_latency_max_s"].get<double>()) << f.dump();
    // And the whole decision (checks, contingency) takes at least as long as its calls.
    EXPECT_GE(f["decision_max_s"].get<double>(), f["replan_latency_max_s"].get<double>()) << f.dump();
    slowest_call = std::max(slowest_call, f["local_attempt_max_s"].get<double>());
    slowest_decision = std::max(slowest_decision, f["replan_latency_max_s"].get<double>());
  }
  ASSERT_GT(slowest_decision, 0.0) << "no flight replanned: the calls are not checked";
  EXPECT_GT(slowest_call, 0.0);
  // The decisions' two kinds apart (issue 34): a flight's slowest decision is its slowest
  // replan decision or its slowest retry from a hold, and the summary's figures are those
  // of its flights.
  for (const char* method : {"de", "sparse-astar"}) {
    std::vector<double> replan;
    double hold_retry = 0.0;
    std::size_t late = 0;
    for (const auto& f : doc["flights"]) {
      if (f["local_replanner"] != method) continue;
      const double r_s = f["replan_decision_max_s"].get<double>(), h_s = f["hold_retry_decision_max_s"].get<double>();
      EXPECT_EQ(std::max(r_s, h_s), f["decision_max_s"].get<double>()) << f.dump();
      if (f["replans"].get<std::size_t>() == 0) {
        EXPECT_EQ(r_s, 0.0) << f.dump();
      } else {
        replan.push_back(r_s);
      }
      hold_retry = std::max(hold_retry, h_s);
      late += f["late_decisions"].get<std::size_t>();
      EXPECT_LE(f["late_decisions"].get<std::size_t>(), f["replans"].get<std::size_t>()) << f.dump();
    }
    const auto& s = doc["summary"][method];
    ASSERT_FALSE(replan.empty()) << method;
    EXPECT_EQ(s["replan_decision_max_s"].get<double>(), *std::max_element(replan.begin(), replan.end()));
    EXPECT_LE(s["replan_decision_p50_s"].get<double>(), s["replan_decision_p99_s"].get<double>());
    EXPECT_LE(s["replan_decision_p99_s"].get<double>(), s["replan_decision_max_s"].get<double>());
    EXPECT_GE(s["replan_decision_p50_s"].get<double>(), *std::min_element(replan.begin(), replan.end()));
    EXPECT_EQ(s["hold_retry_decision_max_s"].get<double>(), hold_retry);
    EXPECT_EQ(s["late_replan_decisions"].get<std::size_t>(), late);
  }
  EXPECT_TRUE(contains(r.output, "replan decision ms p50 / p99 / max")) << r.output;
  // The exit status says whether any flight was unsafe.
  EXPECT_EQ(r.exit_code, unsafe == 0 ? 0 : 1) << r.output;
  for (const char* method : {"de", "sparse-astar"}) {
    const auto& s = doc["summary"][method];
    EXPECT_EQ(s["flights"], 4);
    EXPECT_EQ(s["safe"].get<int>() + s["unavoidable"].get<int>() + s["unsafe"].get<int>(), 4) << s.dump();
  }
  EXPECT_TRUE(contains(slurp(dir / "campaign.md"), "| de |")) << slurp(dir / "campaign.md");
  // The same seed draws the same events and flies them the same way.
  const fs::path again = fresh_dir("campaign-again");
  ASSERT_EQ(run("campaign " + quoted(scene.string()) + " --events 4 --seed 2 --jobs 2 --out " + quoted(again.string()))
                .exit_code,
            r.exit_code);
  const auto doc2 = nlohmann::json::parse(slurp(again / "campaign.json"));
  for (std::size_t i = 0; i < doc["flights"].size(); ++i) {
    EXPECT_EQ(doc["flights"][i]["event"], doc2["flights"][i]["event"]);
    EXPECT_EQ(doc["flights"][i]["outcome"], doc2["flights"][i]["outcome"]);
    EXPECT_EQ(doc["flights"][i]["flown_cost"], doc2["flights"][i]["flown_cost"]);
  }
  fs::remove_all(dir);
  fs::remove_all(again);
}

TEST(CliCampaign, OnlyFliesTheNamedEventsAsTheWholeCampaignAndWritesEachForRun) {
  const fs::path all = fresh_dir("campaign-all");
  const fs::path only = fresh_dir("campaign-only");
  const std::string base = "campaign " + quoted(scene.string()) + " --events 4 --seed 2 --local de --out ";
  const CliRun a = run(base + quoted(all.string()));
  ASSERT_TRUE(a.exit_code == 0 || a.exit_code == 1) << a.output;
  const CliRun o = run(base + quoted(only.string()) + " --only 3,1");
  ASSERT_EQ(o.exit_code, a.exit_code) << o.output;
  const auto whole = nlohmann::json::parse(slurp(all / "campaign.json"));
  const auto part = nlohmann::json::parse(slurp(only / "campaign.json"));
  ASSERT_EQ(whole["flights"].size(), 4u);
  ASSERT_EQ(part["flights"].size(), 2u);
  EXPECT_EQ(part["only_events"], nlohmann::json::array({3, 1}));
  const std::size_t wanted[] = {3, 1};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& f = part["flights"][i];
    const auto& g = whole["flights"][wanted[i]];
    ASSERT_EQ(f["event_index"], wanted[i]);
    EXPECT_EQ(f["event"], g["event"]);
    EXPECT_EQ(f["status"], g["status"]);
    EXPECT_EQ(f["flown_cost"], g["flown_cost"]) << "event " << wanted[i];
    EXPECT_GT(f["flown_cost"].get<double>(), 0.0);
  }
  // Each event's file flies, under `uavplan run`, the flight the campaign flew.
  for (std::size_t i = 0; i < 2; ++i) {
    const fs::path file = only / ("event-" + std::to_string(wanted[i]) + ".yaml");
    ASSERT_TRUE(fs::is_regular_file(file)) << o.output;
    EXPECT_TRUE(contains(o.output, file.string())) << o.output;
    EXPECT_TRUE(contains(slurp(file), "uavplan run " + file.string() + " --local de")) << slurp(file);
    const fs::path dir = fresh_dir("campaign-event-run");
    const CliRun r = run("run " + quoted(file.string()) + " --local de --out " + quoted(dir.string()));
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
    const auto metrics = nlohmann::json::parse(slurp(dir / "metrics.json"));
    EXPECT_EQ(metrics["seed"], 2 + wanted[i]);
    EXPECT_EQ(metrics["flight"]["flown"]["cost"]["cost_j"], part["flights"][i]["flown_cost"]) << file;
    EXPECT_EQ(metrics["flight"]["status"], part["flights"][i]["status"]) << file;
    fs::remove_all(dir);
  }
  // An index past the draw is refused before any flight, naming the option.
  const fs::path never = fresh_dir("campaign-only-never");
  const CliRun bad = run(base + quoted(never.string()) + " --only 4");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(contains(bad.err, "--only") && contains(bad.err, "0 to 3")) << bad.err;
  EXPECT_FALSE(fs::exists(never / "campaign.json"));
  fs::remove_all(all);
  fs::remove_all(only);
  fs::remove_all(never);
}

TEST(CliCampaign, BadOptionsExitTwo) {
  for (const char* args : {"--events 0", "--local none", "--local genetic", "--jobs 0", "--global rrt",
                           "--decision-budget -1", "--decision-budget nan", "--only 1,1", "--mix twice",
                           "--decision-time -1", "--decision-fraction 2", "--decision-clock wall"}) {
    const CliRun r = run("campaign " + quoted(scene.string()) + " " + args + " --out /tmp/uavplan-never");
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  }
  const CliRun clock = run("campaign " + quoted(scene.string()) + " --decision-clock wall --out /tmp/uavplan-never");
  EXPECT_TRUE(contains(clock.err, "--decision-clock") && contains(clock.err, "simulated or measured")) << clock.err;
  const CliRun r = run("campaign " + quoted(scene.string()) + " --global rrt --out /tmp/uavplan-never");
  EXPECT_TRUE(contains(r.err, "--global") && contains(r.err, "refined-sparse-astar")) << r.err;
  EXPECT_FALSE(fs::exists("/tmp/uavplan-never/campaign.json"));
}

TEST(CliCampaign, AMixSetsEachFlightsSceneAndTheEventFileHoldsIt) {
  // --mix hold: the goal closed first, then the random event; event-0.yaml has both, so
  // `uavplan run` flies what the campaign flew.
  const fs::path dir = fresh_dir("campaign-mix");
  const CliRun r = run("campaign " + quoted(scene.string()) +
                       " --events 2 --mix hold --local sparse-astar --only 0 --out " + quoted(dir.string()));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  const auto doc = nlohmann::json::parse(slurp(dir / "campaign.json"));
  EXPECT_EQ(doc["mix"], "hold");
  ASSERT_EQ(doc["flights"].size(), 1u);
  ASSERT_EQ(doc["flights"][0]["setup"].size(), 1u);
  EXPECT_EQ(doc["flights"][0]["setup"][0]["detection"], "broadcast");
  const std::string event_file = slurp(dir / "event-0.yaml");
  EXPECT_TRUE(contains(event_file, "goal-closed-0")) << event_file;
  EXPECT_TRUE(contains(event_file, "campaign-0")) << event_file;
  const CliRun bad = run("campaign " + quoted(scene.string()) + " --mix twice --out /tmp/uavplan-never");
  EXPECT_TRUE(contains(bad.err, "--mix") && contains(bad.err, "way-back")) << bad.err;
}

TEST(CliCampaign, TheGlobalPlannerOptionPlansTheReference) {
  const fs::path paper = fresh_dir("campaign-paper");
  const fs::path refined = fresh_dir("campaign-refined");
  // The paper mountain (the default scene): the small scene's direct flight is certified,
  // which every sparse planner returns before its lattice, so both would plan the same.
  const std::string base = "campaign - --events 1 --local sparse-astar --out ";
  const CliRun a = run(base + quoted(paper.string()));
  const CliRun b = run(base + quoted(refined.string()) + " --global refined-sparse-astar");
  ASSERT_TRUE(a.exit_code == 0 || a.exit_code == 1) << a.output;
  ASSERT_TRUE(b.exit_code == 0 || b.exit_code == 1) << b.output;
  const auto da = nlohmann::json::parse(slurp(paper / "campaign.json"));
  const auto db = nlohmann::json::parse(slurp(refined / "campaign.json"));
  EXPECT_FALSE(contains(da["command"].get<std::string>(), "--global")) << da["command"];
  EXPECT_TRUE(contains(db["command"].get<std::string>(), "--global refined-sparse-astar")) << db["command"];
  EXPECT_EQ(da["global_planner"], "improved-sparse-astar");
  EXPECT_EQ(db["global_planner"], "refined-sparse-astar");
  ASSERT_EQ(da["reference"]["status"], "success");
  ASSERT_EQ(db["reference"]["status"], "success");
  // And it planned: the refined planner's reference is another path (its weighted search,
  // 9 climb branches and relaxation), not the paper planner's.
  EXPECT_NE(db["reference"]["cost"]["cost_j"].get<double>(), da["reference"]["cost"]["cost_j"].get<double>());
  EXPECT_NE(db["reference"]["stats"]["nodes_generated"].get<double>(),
            da["reference"]["stats"]["nodes_generated"].get<double>());
  fs::remove_all(paper);
  fs::remove_all(refined);
}

}  // namespace
