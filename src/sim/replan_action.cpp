#include "uavplan/sim/replan_action.hpp"

namespace uavplan {

std::string_view to_string(ReplanAction action) noexcept {
  switch (action) {
    case ReplanAction::None: return "none";
    case ReplanAction::Replanned: return "replanned";
    case ReplanAction::ReplanFailed: return "replan-failed";
    case ReplanAction::Hold: return "hold";
    case ReplanAction::EmergencyHold: return "emergency-hold";
    case ReplanAction::HoldRetry: return "hold-retry";
    case ReplanAction::HoldExit: return "hold-exit";
    case ReplanAction::Return: return "return";
    case ReplanAction::LeastHarm: return "least-harm";
  }
  return "unknown";
}

}  // namespace uavplan
