#pragma once
// A scenario's text with some of its fields set to other values: what a parameter sweep
// changes between runs (the Python package's `overrides`, docs/python.md).
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace uavplan {

/// One field by its dotted path as the loader names fields ("cost.w_exposure",
/// "map.peaks[2].height_m", "vehicle.ceiling.value_m") and its new value as YAML text
/// ("5", "[1, 2, 3]", "{reference: above_ground, value_m: 300}").
using ScenarioOverride = std::pair<std::string, std::string>;

/// The YAML scenario `text` with each override applied in turn: a missing mapping key
/// is added (the loader then judges it like any other), a list element must exist.
/// Throws InputError naming `source` and the override's path for a path that does not
/// parse or does not lead anywhere, and for a value that is not YAML.
std::string scenario_text_with_overrides(std::string_view text, const std::string& source,
                                         std::span<const ScenarioOverride> overrides);

}  // namespace uavplan
