#pragma once
// The local replanners by name, as missions, campaigns, the command line and the Python
// package choose them.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/local/local_replanner.hpp"

namespace uavplan {

/// A local replanner by its name: "de" (DeLocalReplanner: the chord frame, rescued by the
/// lattice frame), "de-chord" (the chord frame alone), "de-lattice" (both frames),
/// "sparse-astar" (SparseAStarLocalReplanner) or "none" (nullptr: never replan); each
/// reports that name. Throws InputError (field "local_replanner") naming the valid names
/// otherwise.
std::unique_ptr<LocalReplanner> make_local_replanner(std::string_view name);
std::vector<std::string> local_replanner_names();

}  // namespace uavplan
