#pragma once
// A scenario written out again with other pop-up events: a campaign's event as a file
// that `uavplan run` flies alone (docs/safety.md, "One event of a campaign").
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "uavplan/scenario/pop_up_event.hpp"

namespace uavplan {

/// The YAML scenario `text` with its events replaced by `events` and its seed by `seed`;
/// every other field as it was, so load_scenario_text reads back the same scenario but
/// for those two. `comment` (lines without the leading '#') heads the result; the text's
/// own comments are not kept. Numbers are written in the fewest digits that read back bit
/// for bit (round_trip_number). The text must be a scenario the loader accepted (a parse error throws
/// InputError naming `source`); make it relocatable first when it is to be written
/// elsewhere (relocatable_scenario_text).
std::string scenario_text_with_events(std::string_view text, const std::string& source,
                                      std::span<const PopUpEvent> events, std::uint64_t seed, std::string_view comment);

}  // namespace uavplan
