#include "uavplan/vehicle/violation.hpp"

#include <algorithm>

namespace uavplan {

std::string_view to_string(ViolationKind kind) noexcept {
  switch (kind) {
    case ViolationKind::NonFinite: return "non_finite";
    case ViolationKind::TooFewPoints: return "too_few_points";
    case ViolationKind::OutOfBounds: return "out_of_bounds";
    case ViolationKind::MinLegLength: return "min_leg_length";
    case ViolationKind::MaxRange: return "max_range";
    case ViolationKind::Clearance: return "clearance";
    case ViolationKind::LateralClearance: return "lateral_clearance";
    case ViolationKind::TurnRadius: return "turn_radius";
    case ViolationKind::PitchRadius: return "pitch_radius";
    case ViolationKind::Turn: return "turn";
    case ViolationKind::Climb: return "climb";
    case ViolationKind::NoFlyZone: return "no_fly_zone";
    case ViolationKind::Ceiling: return "ceiling";
    case ViolationKind::TimeOrder: return "time_order";
    case ViolationKind::Speed: return "speed";
    case ViolationKind::TurnRate: return "turn_rate";
    case ViolationKind::PitchRate: return "pitch_rate";
    case ViolationKind::Tracking: return "tracking";
  }
  return "unknown";
}

std::size_t ValidationReport::count(ViolationKind kind) const noexcept {
  return static_cast<std::size_t>(
      std::count_if(violations.begin(), violations.end(), [kind](const Violation& v) { return v.kind == kind; }));
}

}  // namespace uavplan
