#include "uavplan/local/local_replanner_factory.hpp"

#include <optional>

#include "uavplan/core/input_error.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"

namespace uavplan {

std::vector<std::string> local_replanner_names() {
  // The paper's DE and the ablation's rows, each with one of our additions; any other
  // combination is taken too (make_local_replanner), but is not a row anyone reads.
  return {"de",
          "de-chord",
          "de-lattice",
          "de-paper",
          "de-paper+seed",
          "de-paper+polish",
          "de-paper+shade",
          "de-paper+rescue",
          "de-paper+finalists",
          "de-paper+stall",
          "de-paper+taut",
          "sparse-astar",
          "none"};
}

std::unique_ptr<LocalReplanner> make_local_replanner(std::string_view name) {
  if (name == "de") return std::make_unique<DeLocalReplanner>();
  if (name == "de-chord") {
    // The chord frame alone, without the lattice frame's rescue: DE as it was before the
    // rescue became the default (docs/local-replanning.md, "A lattice frame").
    DeLocalReplannerOptions o;
    o.lattice_frame_budget_fraction = 0.0;
    return std::make_unique<DeLocalReplanner>(o);
  }
  if (name == "de-lattice") {
    // DE in both frames, the chord's and the local sparse A*'s detour's
    // (docs/local-replanning.md, "A lattice frame").
    DeLocalReplannerOptions o;
    o.lattice_frame_budget_fraction = 0.3;
    o.lattice_use = DeLatticeUse::Beside;
    return std::make_unique<DeLocalReplanner>(o);
  }
  if (const std::optional<DeAdditions> additions = parse_paper_de_name(name)) {
    return std::make_unique<DeLocalReplanner>(paper_de_options(*additions));
  }
  if (name == "sparse-astar") return std::make_unique<SparseAStarLocalReplanner>();
  if (name == "none") return nullptr;
  std::string valid;
  for (const auto& n : local_replanner_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "local_replanner", "unknown local replanner '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace uavplan
