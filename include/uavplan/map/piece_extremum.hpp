#pragma once
#include <cstdint>
#include <limits>

namespace uavplan {

/// The largest value of some function along a path piece and where (piece parameter u).
/// On lines it is exact; on arcs it is an upper bound within the stated tolerance, so a
/// check never passes a piece whose true value is larger.
struct PieceExtremum {
  double value = -std::numeric_limits<double>::infinity();
  double u = 0.0;
  /// Which obstacle produced it: -1 the height grid (terrain and threats), otherwise
  /// the index of the building in the map's list.
  std::int64_t building = -1;
};

/// How far a piece query goes. A decision (is the value above decide_at?) may stop as
/// soon as the answer is certain and need not refine bounds that are already below it;
/// a precise query refines arcs to the tolerance everywhere, for reports.
struct PieceQuery {
  double decide_at = std::numeric_limits<double>::infinity();
  bool precise = false;
  /// Arcs are bounded by subdivision until the bound is within this of the true maximum.
  static constexpr double arc_tolerance_m = 1e-3;
};

}  // namespace uavplan
