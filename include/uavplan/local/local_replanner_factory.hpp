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
/// "de-paper" (the paper's Algorithm 1 and Table 1, paper_de_options), the same with some
/// of our additions ("de-paper+seed", "de-paper+seed+polish", ..., parse_paper_de_name),
/// "sparse-astar" (SparseAStarLocalReplanner) or "none" (nullptr: never replan); each
/// reports that name (a de-paper name with its additions in their canonical order).
/// Throws InputError (field "local_replanner") naming the valid names otherwise.
std::unique_ptr<LocalReplanner> make_local_replanner(std::string_view name);
/// The names make_local_replanner takes, de-paper with one addition at a time among them.
std::vector<std::string> local_replanner_names();

}  // namespace uavplan
