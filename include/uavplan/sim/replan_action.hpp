#pragma once
#include <string_view>

namespace uavplan {

/// What the flight did about an event (DetectionRecord::action) or in a contingency
/// (ContingencyRecord::action). to_string gives the names the reports use.
enum class ReplanAction {
  None,           ///< "none": the plan was unaffected, or no hold or return could be validated
  Replanned,      ///< "replanned": a repair was accepted
  ReplanFailed,   ///< "replan-failed": no repair, and nothing else was taken
  Hold,           ///< "hold": entered a validated loiter
  EmergencyHold,  ///< "emergency-hold": a loiter judged without most of the tracking tolerance
  HoldRetry,      ///< "hold-retry": looked for a continuation from a hold
  HoldExit,       ///< "hold-exit": left a hold on an accepted continuation
  Return,         ///< "return": turned back to the start
  LeastHarm,      ///< "least-harm": nothing certified, the least harmful escape flown
};

std::string_view to_string(ReplanAction action) noexcept;

/// A repair, hold or way back: an answer to the event that is itself an escape.
constexpr bool answers_the_event(ReplanAction a) noexcept {
  return a != ReplanAction::None && a != ReplanAction::ReplanFailed && a != ReplanAction::LeastHarm;
}

}  // namespace uavplan
