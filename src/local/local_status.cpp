#include "uavplan/local/local_replanner.hpp"

namespace uavplan {

std::string_view to_string(LocalStatus status) noexcept {
  switch (status) {
    case LocalStatus::Success: return "success";
    case LocalStatus::Infeasible: return "infeasible";
    case LocalStatus::Budget: return "budget";
    case LocalStatus::InvalidProblem: return "invalid-problem";
  }
  return "unknown";
}

}  // namespace uavplan
