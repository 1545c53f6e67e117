#pragma once
// The run directory `uavplan run` writes (docs/simulation.md lists every file and key).
#include <filesystem>
#include <string>

#include "interruption.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan::cli {

/// The YAML text behind a scenario argument (file, run directory, or the built-in scene),
/// copied verbatim into DIR/scenario.yaml.
std::string scenario_argument_text(const std::string& argument);

/// Owns DIR/scenario.yaml, unless it is the scenario file being read (`run DIR --out
/// DIR`): that input is then replaced by its own copy at the end, never removed.
void own_scenario_copy(OwnedOutputs& owned, const std::filesystem::path& dir, const std::string& scenario_argument);

/// DIR/scenario.yaml, reference.csv, waypoints.csv, trajectory.csv, events.json and
/// metrics.json, each written atomically. A mission whose global plan failed still gets
/// metrics.json (and an empty flight).
void write_run_directory(const std::filesystem::path& dir, const std::string& scenario_text, const Scenario& scenario,
                         const MissionRun& run);

}  // namespace uavplan::cli
