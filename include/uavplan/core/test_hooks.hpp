#pragma once
// Test-only: a long phase of a command tells a waiting test that it is under way, so that
// the interruption tests (tests/cli/interrupt_cli_test.cpp) send their signal inside it
// instead of after a sleep that a loaded machine may stretch past the phase (or a fast
// one past its end). Unset, a call costs one read of a value read from the environment
// once.
#include "uavplan/core/stop_token.hpp"

namespace uavplan::test_hooks {

/// The long phases a test can wait for, by their names in the environment.
enum class Phase {
  Search,    ///< "search": a best-first search past its first poll
  Flight,    ///< "flight": a simulated flight past its first step
  MapWrite,  ///< "map-write": the GeoTIFF map past its first row
  Figures,   ///< "figures": a plot past its first figure (written, the next not begun)
};

/// UAVPLAN_TEST_READY=PHASE:FILE in the environment: the first time `phase` is under way
/// in this process, writes FILE (the phase's name) and holds there until `stop` is
/// requested, so the test's signal arrives inside the phase whatever the machine's speed;
/// the phase then goes on and must stop on its own polls. The hold ends after 10 minutes
/// whatever happens, so a stray variable cannot hang a program for good.
void under_way(Phase phase, const StopToken& stop);

}  // namespace uavplan::test_hooks
