#include "uavplan/local/local_seed_summary.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/cost/cost_comparison.hpp"

namespace uavplan {

LocalSeedSummary summarise_local_seeds(std::span<const std::vector<LocalOutcome>> seeds) {
  if (seeds.empty() || seeds.front().empty()) {
    throw std::invalid_argument("local seed summary: no seed, or no replanner");
  }
  const std::size_t rows = seeds.front().size();
  for (const auto& s : seeds) {
    if (s.size() != rows) throw std::invalid_argument("local seed summary: the seeds' rows differ");
  }
  const double inf = std::numeric_limits<double>::infinity();
  LocalSeedSummary out;
  out.rows.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<double> js, evaluations;
    LocalRowSummary& row = out.rows[r];
    for (const auto& s : seeds) {
      const LocalOutcome& o = s[r];
      row.feasible += o.feasible;
      js.push_back(o.feasible ? o.j : inf);
      evaluations.push_back(double(o.evaluations));
      row.ours_cheaper += r > 0 && s.front().feasible && (!o.feasible || cheaper_beyond_rounding(s.front().j, o.j));
    }
    row.median_j = interpolated_quantile(js, 0.5);
    row.evaluations_p50 = interpolated_quantile(evaluations, 0.5);
  }
  for (const auto& s : seeds) {
    double best_peer = inf;
    for (std::size_t r = 1; r < rows; ++r) {
      if (s[r].feasible) best_peer = std::min(best_peer, s[r].j);
    }
    if (!s.front().feasible) continue;
    if (best_peer < inf) out.ratios.push_back(s.front().j / best_peer);
    out.ours_cheapest += cheaper_beyond_rounding(s.front().j, best_peer);
  }
  if (!out.ratios.empty()) {
    out.ratio_median = interpolated_quantile(out.ratios, 0.5);
    out.ratio_worst = *std::max_element(out.ratios.begin(), out.ratios.end());
  }
  return out;
}

}  // namespace uavplan
