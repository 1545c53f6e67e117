#pragma once
// Seeded random whole scenarios for property tests (issue 11, item 2). A world is written
// as scenario YAML and read back through load_scenario_text, so every world also
// exercises the loader; the loader's verdict on the start and the goal is the one that
// counts (a refused world is regenerated from a derived seed, and the refusals counted).
//
// Kept in tests/support rather than the library: the only consumers are tests, and the
// output is the public scenario format, so a future `uavplan campaign --random` can take
// this file into src/scenario as it is without a second format to keep in step.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/scenario/scenario.hpp"

namespace uavplan::test {

/// Small: 3-6 km squares on a 50 m grid, short legs and slow vehicles (street scale).
/// Medium: 8-14 km squares on a 100 m grid, the paper's scale.
enum class WorldSize { Small, Medium };

/// Easy: a few obstacles. Cluttered: many buildings, zones, threats and peaks.
/// WalledIn: the goal stands inside a closed ring of buildings taller than the ceiling,
/// so that no feasible path exists (the planners must say so).
enum class WorldKind { Easy, Cluttered, WalledIn };

std::string_view to_string(WorldSize size) noexcept;
std::string_view to_string(WorldKind kind) noexcept;

struct RandomWorld {
  std::uint64_t seed = 0;       ///< the seed asked for
  std::uint64_t used_seed = 0;  ///< the derived seed of the world the loader accepted
  WorldSize size = WorldSize::Small;
  WorldKind kind = WorldKind::Easy;
  std::string yaml;
  Scenario scenario;
  /// Worlds the loader refused for their start or goal before this one, with its messages.
  std::size_t refusals = 0;
  std::vector<std::string> refusal_reasons;
};

/// The YAML text of one world (deterministic in its arguments).
std::string random_world_yaml(std::uint64_t seed, WorldSize size, WorldKind kind);

/// Most derived seeds tried before giving up.
inline constexpr int max_world_attempts = 64;

/// A world the loader accepts: the YAML of `seed`, and when the loader refuses its start
/// or goal, of seeds derived from it, until one is accepted. Any other loader error is a
/// bug of the generator and is rethrown; so is running out of attempts (std::runtime_error).
RandomWorld make_random_world(std::uint64_t seed, WorldSize size, WorldKind kind);

/// The kind and size a property test draws for world number `index` of a run: one world
/// in eight walled in, three in eight cluttered, one in three medium-sized.
WorldKind world_kind_for(std::uint64_t index) noexcept;
WorldSize world_size_for(std::uint64_t index) noexcept;

}  // namespace uavplan::test
