#include "uavplan/plot/run_directory_plot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::plot {

namespace {

namespace fs = std::filesystem;

constexpr FigureSize small{360, 240};

/// A run directory as `uavplan run` writes it (docs/simulation.md), with made-up paths.
fs::path make_run_dir(const std::string& name, bool with_reference, const std::string& events) {
  const fs::path dir = fs::temp_directory_path() / ("uavplan_plotdir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The paper scene on a 500 m grid: the same layers, 25 times fewer nodes to build.
  std::string yaml(builtin_paper_mountain_yaml());
  const auto at = yaml.find("resolution_m: 100\n");
  if (at != std::string::npos) yaml.replace(at, 17, "resolution_m: 500");
  write_file_atomically(dir / "scenario.yaml", yaml);
  Trajectory reference, flown;
  reference.points = {{2000, 2000, 600}, {20000, 11000, 950}, {35000, 20000, 900}};
  flown.points = {{2000, 2000, 600}, {20000, 11000, 950}, {30000, 12000, 950}, {35000, 20000, 900}};
  if (with_reference) {
    write_trajectory_csv(dir / "reference.csv", reference);
    write_trajectory_csv(dir / "trajectory.csv", flown);
    write_trajectory_csv(dir / "waypoints.csv", flown);
  } else {
    write_trajectory_csv(dir / "trajectory.csv", reference);
  }
  if (!events.empty()) write_file_atomically(dir / "events.json", events);
  return dir;
}

const std::string detected_events = R"({
  "detections": [{"name": "pop-up-threat", "kind": "threat", "detection": "sensor",
                  "time_s": 400.0, "position": [26000, 12000, 950]}],
  "replans": [{"index": 0, "time_s": 400.0, "position": [26000.0, 12000.0, 950.0],
               "causes": ["pop-up-threat"], "attempts": []}]
})";

bool has_threat(const EquivalentDigitalMap& map, const std::string& name) {
  const auto& t = map.spec().threats;
  return std::any_of(t.begin(), t.end(), [&](const Threat& x) { return x.name == name; });
}

}  // namespace

TEST(RunDirectoryPlot, ReadsARunDirectoryAndFusesTheDetectedEvents) {
  const auto dir = make_run_dir("run", true, detected_events);
  const RunDirectoryContents c = load_run_directory(dir);
  ASSERT_TRUE(c.map);
  EXPECT_TRUE(has_threat(*c.map, "pop-up-threat"));
  EXPECT_EQ(c.data.reference.size(), 3u);
  EXPECT_EQ(c.data.flown.size(), 4u);
  EXPECT_EQ(c.data.waypoints.size(), 4u);
  ASSERT_EQ(c.data.replan_positions.size(), 1u);
  EXPECT_DOUBLE_EQ(c.data.replan_positions[0].x(), 26000.0);
  EXPECT_NE(std::find(c.data.pop_up_names.begin(), c.data.pop_up_names.end(), "pop-up-threat"),
            c.data.pop_up_names.end());
  EXPECT_DOUBLE_EQ(c.data.min_clearance_m, 40.0);
  EXPECT_EQ(c.data.ceiling.reference, Ceiling::Reference::AboveDatum);
  fs::remove_all(dir);
}

TEST(RunDirectoryPlot, UndetectedEventIsNotFused) {
  const auto dir = make_run_dir("undetected", true, R"({"detections": [], "replans": []})");
  const RunDirectoryContents c = load_run_directory(dir);
  EXPECT_FALSE(has_threat(*c.map, "pop-up-threat"));
  EXPECT_TRUE(c.data.replan_positions.empty());
  fs::remove_all(dir);
}

TEST(RunDirectoryPlot, PlanDirectoryDrawsItsTrajectoryAsTheReference) {
  const auto dir = make_run_dir("plan", false, "");
  const RunDirectoryContents c = load_run_directory(dir);
  EXPECT_EQ(c.data.reference.size(), 3u);
  EXPECT_TRUE(c.data.flown.empty());
  EXPECT_TRUE(has_threat(*c.map, "pop-up-threat"));  // no events.json: the whole scene
  const std::vector<FigureFormat> png{FigureFormat::Png};
  const auto files = plot_run_directory(dir, png, small);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_TRUE(fs::is_regular_file(dir / "figures" / "perspective.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "figures" / "top.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "figures" / "profile.png"));
  fs::remove_all(dir);
}

TEST(RunDirectoryPlot, FailedRunWithHeaderOnlyFilesStillDrawsTheMap) {
  const auto dir = make_run_dir("failed", true, R"({"detections": [], "replans": []})");
  for (const char* name : {"reference.csv", "trajectory.csv", "waypoints.csv"}) {
    write_file_atomically(dir / name, "x,y,z\n");
  }
  const RunDirectoryContents c = load_run_directory(dir);
  EXPECT_TRUE(c.data.reference.empty());
  EXPECT_TRUE(c.data.flown.empty());
  const std::vector<FigureFormat> png{FigureFormat::Png};
  EXPECT_EQ(plot_run_directory(dir, png, small).size(), 3u);
  fs::remove_all(dir);
}

TEST(RunDirectoryPlot, TitleNamesTheMethodsFromMetrics) {
  const auto dir = make_run_dir("title", true, R"({"detections": [], "replans": []})");
  write_file_atomically(dir / "metrics.json",
                        R"({"global_planner": "improved-sparse-astar", "local_replanner": "de"})");
  EXPECT_EQ(load_run_directory(dir).data.title, "paper-mountain - improved-sparse-astar + de");
  fs::remove_all(dir);
}

TEST(RunDirectoryPlot, BadInputNamesTheFile) {
  const auto missing = fs::temp_directory_path() / "uavplan_plotdir_does_not_exist";
  EXPECT_THROW(load_run_directory(missing), InputError);

  const auto dir = make_run_dir("bad", true, "{not json");
  try {
    (void)load_run_directory(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("events.json"), std::string::npos); }
  write_file_atomically(dir / "events.json", R"({"detections": [], "replans": [{"position": [1, 2]}]})");
  EXPECT_THROW(load_run_directory(dir), InputError);
  fs::remove(dir / "events.json");
  fs::remove(dir / "scenario.yaml");
  EXPECT_THROW(load_run_directory(dir), InputError);
  fs::remove_all(dir);
}

}  // namespace uavplan::plot
