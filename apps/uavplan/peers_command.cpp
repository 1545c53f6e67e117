// `uavplan bench peers [SCENARIO]`: our planners against their peers on the same problem,
// from one run. Global: improved sparse A* against OMPL's RRT*, Informed RRT*, BIT* and
// RRTConnect (time to the first solution and the first feasible one, best J within each
// budget, our validator's verdict on every peer path, ratio ours / best feasible peer).
// Local: the scenario's first pop-up as `uavplan run` poses it, our DE against pagmo2's
// algorithms at equal objective evaluations. Built only with -DUAVPLAN_WITH_PEERS=ON.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_peers.hpp"
#include "fixed_format.hpp"
#include "option_errors.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/local_seed_summary.hpp"
#include "uavplan/peers/ompl_global_planner.hpp"
#include "uavplan/peers/pagmo_local_peers.hpp"
#include "uavplan/peers/pop_up_problem.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/scenario/random_endpoints.hpp"

namespace uavplan::cli {

namespace {

std::string budget_label(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gs", seconds);
  return buf;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

/// "feasible" or the violation kinds with their counts ("turn x12, min_leg_length x3").
std::string verdict_text(const ValidationReport& v) {
  if (v.feasible()) return "feasible";
  std::map<std::string, int> kinds;
  for (const Violation& x : v.violations) ++kinds[std::string(to_string(x.kind))];
  std::string s;
  for (const auto& [k, n] : kinds) s += (s.empty() ? "" : ", ") + k + " x" + std::to_string(n);
  return s.empty() ? "not validated" : s;
}

nlohmann::json violation_counts(const ValidationReport& v) {
  nlohmann::json j = nlohmann::json::object();
  for (const Violation& x : v.violations) {
    const std::string k(to_string(x.kind));
    j[k] = j.value(k, 0) + 1;
  }
  return j;
}

struct BudgetPoint {
  double budget_s = 0.0;
  bool has_solution = false;
  double time_s = 0.0;  ///< when the planner's best solution by then was reported
  PlanResult judged;    ///< that solution, judged by our validator
  /// The cheapest solution reported by then that our validator accepts (the planner's
  /// own best by its straight-line J may be rejected while an earlier one is not).
  bool has_feasible = false;
  double feasible_time_s = 0.0;
  PlanResult best_feasible;
};

struct PeerRun {
  std::string name;
  PlanStatus status = PlanStatus::NoPath;
  std::size_t solutions = 0;
  double first_solution_s = std::numeric_limits<double>::quiet_NaN();
  double first_feasible_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<BudgetPoint> at;
};

PeerRun run_ompl(OmplPlannerKind kind, const PlanningProblem& pb, const std::vector<double>& budgets) {
  OmplGlobalPlanner planner({.kind = kind});
  const PlanResult end = planner.plan(pb, {.time_budget_s = budgets.back()});
  PeerRun run;
  run.name = std::string(planner.name());
  run.status = end.status;
  const auto& h = planner.history();
  run.solutions = h.size();
  if (!h.empty()) run.first_solution_s = h.front().time_s;
  // Judged after the run, so the judging is not in the planner's time.
  std::vector<PlanResult> judged;
  judged.reserve(h.size());
  for (const OmplSolution& s : h) judged.push_back(judge_waypoints(pb, s.points));
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (judged[i].feasible()) {
      run.first_feasible_s = h[i].time_s;
      break;
    }
  }
  for (double b : budgets) {
    BudgetPoint p;
    p.budget_s = b;
    for (std::size_t i = 0; i < h.size() && h[i].time_s <= b; ++i) {
      p.has_solution = true;
      p.time_s = h[i].time_s;
      p.judged = judged[i];
      if (judged[i].feasible() && (!p.has_feasible || judged[i].cost.total < p.best_feasible.cost.total)) {
        p.has_feasible = true;
        p.feasible_time_s = h[i].time_s;
        p.best_feasible = judged[i];
      }
    }
    run.at.push_back(std::move(p));
  }
  return run;
}

/// "latest J[*] / best feasible J": * marks a latest path our validator rejects.
std::string cell(const BudgetPoint& p) {
  if (!p.has_solution) return "-";
  char buf[64];
  if (p.has_feasible) {
    std::snprintf(buf, sizeof buf, "%.0f%s / %.0f", p.judged.cost.total, p.judged.feasible() ? "" : "*",
                  p.best_feasible.cost.total);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f* / -", p.judged.cost.total);
  }
  return buf;
}

struct LocalRow {
  std::string name;
  bool seeded = true;
  LocalResult result;
};

nlohmann::json local_json(const LocalRow& r) {
  return {{"name", r.name},
          {"seeded_population", r.seeded},
          {"status", std::string(to_string(r.result.status))},
          {"feasible", r.result.status == LocalStatus::Success},
          {"J", num(r.result.cost.total)},
          {"length_m", num(r.result.cost.length_m)},
          {"exposure_m", num(r.result.cost.exposure_m)},
          {"evaluations", r.result.evaluations},
          {"generations", r.result.iterations},
          {"wall_time_s", r.result.wall_time_s},
          {"verdict", to_json(r.result.verdict)}};
}

/// Our DE and every pagmo2 algorithm (from our starting members and from pagmo's uniform
/// population) on one local problem, the peers at our evaluation count.
struct LocalComparison {
  std::vector<LocalRow> rows;  ///< ours first
  DeOptions ours_de;           ///< our DE's engine settings (the time budget and seed aside)
  bool ours_pull = true;       ///< our DE's certified detour pulled taut (its taut_pull)
  bool peers_pull = false;     ///< every peer's certified detour pulled taut by the same step
  std::size_t evaluations = 0;
  double best_peer = std::numeric_limits<double>::infinity();
  std::string best_name;

  bool ours_ok() const { return rows.front().result.status == LocalStatus::Success; }
  double ratio() const {
    return ours_ok() && std::isfinite(best_peer) ? rows.front().result.cost.total / best_peer
                                                 : std::numeric_limits<double>::quiet_NaN();
  }
};

std::string row_label(const LocalRow& r) { return r.name + (r.seeded ? " (seeded)" : " (uniform)"); }

LocalComparison compare_local(const LocalProblem& lp, const DeLocalReplannerOptions& ours, bool peers_pull) {
  LocalComparison c;
  c.ours_de = ours.de;
  c.ours_pull = ours.taut_pull;
  c.peers_pull = peers_pull;
  DeLocalReplanner de(ours);
  c.rows.push_back({"de (ours, seeds + DE + polish)", true, de.replan(lp)});
  c.evaluations = std::max<std::size_t>(c.rows.front().result.evaluations, 80);
  for (bool seeded : {true, false}) {
    for (PagmoAlgorithm alg : pagmo_algorithms()) {
      PagmoLocalOptions o;
      o.algorithm = alg;
      o.evaluations = c.evaluations;
      o.seeded_population = seeded;
      o.taut_pull = peers_pull;
      c.rows.push_back({std::string(to_string(alg)), seeded, run_pagmo_local(lp, o)});
    }
  }
  for (std::size_t i = 1; i < c.rows.size(); ++i) {
    const LocalRow& r = c.rows[i];
    if (r.result.status == LocalStatus::Success && r.result.cost.total < c.best_peer) {
      c.best_peer = r.result.cost.total;
      c.best_name = row_label(r);
    }
  }
  return c;
}

void print_local(const LocalComparison& c, const LocalProblem& lp) {
  std::printf("first pop-up detour, chord %.0f m, budget %zu evaluations (ours' count)\n",
              (lp.local_goal - lp.local_start).norm(), c.evaluations);
  std::printf("ours: %s, archive %s, CR history from %g, spread stop %g, stall %zu generations\n",
              std::string(to_string(c.ours_de.strategy)).c_str(), c.ours_de.archive ? "on" : "off",
              c.ours_de.shade_memory_cr, c.ours_de.tolerance, c.ours_de.stall_generations);
  std::printf("taut pull (beyond the evaluations): ours %s, the peers %s\n", c.ours_pull ? "on" : "off",
              c.peers_pull ? "on" : "off");
  std::printf("%-32s %-8s %10s %8s %10s %8s  %s\n", "replanner", "start", "J", "evals", "time ms", "J ratio",
              "verdict");
  const double ours_j = c.rows.front().result.cost.total;
  for (const LocalRow& r : c.rows) {
    const bool ok = r.result.status == LocalStatus::Success;
    std::printf("%-32s %-8s %10.1f %8zu %10.2f %8.4f  %s\n", r.name.c_str(), r.seeded ? "seeded" : "uniform",
                r.result.cost.total, r.result.evaluations, 1e3 * r.result.wall_time_s,
                ok ? ours_j / r.result.cost.total : std::numeric_limits<double>::quiet_NaN(),
                verdict_text(r.result.verdict).c_str());
  }
  const double ratio = c.ratio();
  std::printf("ours J / best feasible peer (%s): %s\n", c.best_name.empty() ? "none" : c.best_name.c_str(),
              std::isfinite(ratio) ? fixed(ratio, 4).c_str() : "n/a");
}

nlohmann::json local_json(const LocalComparison& c, const LocalProblem& lp) {
  nlohmann::json jrows = nlohmann::json::array();
  for (const LocalRow& r : c.rows) jrows.push_back(local_json(r));
  return {{"problem",
           {{"approach_from", {lp.approach_from.x(), lp.approach_from.y(), lp.approach_from.z()}},
            {"local_start", {lp.local_start.x(), lp.local_start.y(), lp.local_start.z()}},
            {"local_goal", {lp.local_goal.x(), lp.local_goal.y(), lp.local_goal.z()}},
            {"depart_to", {lp.depart_to.x(), lp.depart_to.y(), lp.depart_to.z()}},
            {"max_length_m", lp.max_length_m},
            {"time_budget_s", lp.time_budget_s},
            {"seed", lp.seed}}},
          {"evaluation_budget", c.evaluations},
          {"ours_de",
           {{"strategy", std::string(to_string(c.ours_de.strategy))},
            {"tolerance", c.ours_de.tolerance},
            {"stall_generations", c.ours_de.stall_generations},
            {"archive", c.ours_de.archive},
            {"shade_memory_f", c.ours_de.shade_memory_f},
            {"shade_memory_cr", c.ours_de.shade_memory_cr},
            {"taut_pull", c.ours_pull}}},
          {"peers_taut_pull", c.peers_pull},
          {"rows", jrows},
          {"best_feasible_peer", c.best_name.empty() ? nlohmann::json() : nlohmann::json(c.best_name)},
          {"ratio_ours_to_best_feasible_peer", num(c.ratio())}};
}

/// `--local-seeds N`: per row, the feasible count, the median J and in how many seeds ours
/// was cheaper; then ours / best peer (local_seed_summary.hpp).
nlohmann::json print_local_seeds(const std::vector<LocalComparison>& runs, std::uint64_t seed) {
  std::vector<std::vector<LocalOutcome>> outcomes;
  for (const LocalComparison& c : runs) {
    std::vector<LocalOutcome>& o = outcomes.emplace_back();
    for (const LocalRow& r : c.rows) {
      o.push_back({r.result.status == LocalStatus::Success, r.result.cost.total, r.result.evaluations});
    }
  }
  const LocalSeedSummary sum = summarise_local_seeds(outcomes);
  const std::size_t n = runs.size();
  std::printf("\nlocal replanning over %zu seeds (%llu to %llu), each at ours' evaluation count:\n", n,
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed + n - 1));
  std::printf("%-32s %-8s %9s %10s %12s %16s\n", "replanner", "start", "feasible", "median J", "evals p50",
              "ours cheaper in");
  nlohmann::json jrows = nlohmann::json::array();
  for (std::size_t i = 0; i < sum.rows.size(); ++i) {
    const LocalRowSummary& row = sum.rows[i];
    const LocalRow& r = runs.front().rows[i];
    const std::string cheaper = i == 0 ? "-" : std::to_string(row.ours_cheaper) + " / " + std::to_string(n);
    std::printf("%-32s %-8s %4zu / %-3zu %10s %12.0f %16s\n", r.name.c_str(), r.seeded ? "seeded" : "uniform",
                row.feasible, n, std::isfinite(row.median_j) ? fixed(row.median_j, 1).c_str() : "-",
                row.evaluations_p50, cheaper.c_str());
    jrows.push_back({{"name", r.name},
                     {"seeded_population", r.seeded},
                     {"feasible", row.feasible},
                     {"median_J", num(row.median_j)},
                     {"evaluations_p50", row.evaluations_p50},
                     {"ours_cheaper", i == 0 ? nlohmann::json() : nlohmann::json(row.ours_cheaper)}});
  }
  std::printf(
      "ours J / best feasible peer: median %s, worst %s (over %zu seeds where both found one); "
      "ours cheapest of all in %zu of %zu\n",
      std::isfinite(sum.ratio_median) ? fixed(sum.ratio_median, 4).c_str() : "n/a",
      std::isfinite(sum.ratio_worst) ? fixed(sum.ratio_worst, 4).c_str() : "n/a", sum.ratios.size(), sum.ours_cheapest,
      n);
  return {{"seeds", n},
          {"first_seed", seed},
          {"rows", jrows},
          {"ratios", sum.ratios},
          {"ratio_median", num(sum.ratio_median)},
          {"ratio_worst", num(sum.ratio_worst)},
          {"ours_cheapest", sum.ours_cheapest}};
}

/// Our configurations in every comparison: the paper's improved sparse A* (the default
/// reference planner), the refined one (docs/performance.md, "Refined sparse A*") and the
/// paper's baseline sparse A*, so that a pair any of them leaves unsolved is seen (issue 34).
constexpr int ours_count = 3;
constexpr const char* ours_names[ours_count] = {"improved-sparse-astar", "refined-sparse-astar", "sparse-astar"};

/// One random pair: ours (every configuration) and the best feasible peer at the budget.
struct PairRow {
  std::size_t index = 0;  ///< in the draw of --pairs N
  EndpointPair pair;
  PlanResult ours[ours_count];
  double best_peer_j = std::numeric_limits<double>::infinity();
  double best_peer_time_s = std::numeric_limits<double>::quiet_NaN();  ///< when it reported that path
  std::string best_peer;
  std::vector<PeerRun> peers;
  bool compared(int v) const { return ours[v].feasible() && std::isfinite(best_peer_j); }
  double ratio(int v) const {
    return compared(v) ? ours[v].cost.total / best_peer_j : std::numeric_limits<double>::quiet_NaN();
  }
};

/// Over the pairs, for one of our configurations.
struct PairSummary {
  std::vector<double> ratios, times;
  std::size_t only_ours = 0, only_peer = 0, neither = 0;
  double worst() const {
    return ratios.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(ratios.begin(), ratios.end());
  }
};

PairSummary summarise(const std::vector<PairRow>& rows, int v) {
  PairSummary m;
  for (const PairRow& r : rows) {
    m.times.push_back(r.ours[v].stats.wall_time_s);
    if (r.compared(v)) {
      m.ratios.push_back(r.ratio(v));
    } else if (r.ours[v].feasible()) {
      ++m.only_ours;
    } else if (std::isfinite(r.best_peer_j)) {
      ++m.only_peer;
    } else {
      ++m.neither;
    }
  }
  return m;
}

/// [[x, y, z], ...]: the waypoints, so that a pair's routes can be compared afterwards.
nlohmann::json points_json(const std::vector<Vec3>& points) {
  nlohmann::json j = nlohmann::json::array();
  for (const Vec3& p : points) j.push_back({p.x(), p.y(), p.z()});
  return j;
}

nlohmann::json ours_json(const PlanResult& r) {
  return {{"status", std::string(to_string(r.status))},
          {"feasible", r.feasible()},
          {"J", r.found() ? num(r.cost.total) : nlohmann::json()},
          {"length_m", r.found() ? num(r.cost.length_m) : nlohmann::json()},
          {"exposure_m", r.found() ? num(r.cost.exposure_m) : nlohmann::json()},
          {"waypoints", points_json(r.trajectory.points)},
          {"wall_time_s", r.stats.wall_time_s},
          {"verdict", to_json(r.verdict)}};
}

/// `--pairs N`: N seeded random start/goal pairs over the scenario's map, each planned by
/// ours (default, and with the optional search stages) and by every OMPL planner for the
/// pair budget; the per-pair ratio of J, and the median and worst over the pairs both
/// sides solved.
int run_bench_peers_pairs(const PeersArgs& a) {
  if (!(a.pair_budget_s > 0.0) || !std::isfinite(a.pair_budget_s) || a.pair_budget_s > 3600.0) {
    throw InputError("", "--pair-budget", "must be a positive number of seconds, at most 3600");
  }
  if (a.pairs > 10000) throw InputError("", "--pairs", "at most 10000 pairs");
  if (a.only_pair && *a.only_pair >= a.pairs) throw InputError("", "--only-pair", "give a pair index below --pairs");
  const Mission mission(load_scenario_argument(a.scenario));
  const Scenario& scenario = mission.scenario();
  const std::uint64_t seed = a.seed.value_or(scenario.seed);
  set_ompl_seed(static_cast<std::uint32_t>(seed));
  const std::vector<EndpointPair> pairs = naming_options({{"count", "--pairs"}}, [&] {
    return random_endpoint_pairs(mission.map(), mission.validator(), scenario.vehicle,
                                 {.count = a.pairs, .seed = seed});
  });

  std::printf(
      "uavplan bench peers --pairs %zu: %s (seed %llu), OMPL budget %gs per planner and pair\n"
      "J of each pair by ours (improved = the paper's planner; refined = refined-sparse-astar) and by the best\n"
      "OMPL path our validator accepts within the budget; ratio = ours / that peer\n\n",
      a.pairs, scenario.name.c_str(), static_cast<unsigned long long>(seed), a.pair_budget_s);
  std::printf("%4s %8s %9s %7s %9s %7s %9s %7s %9s %7s %-22s %7s %7s %7s\n", "pair", "chord m", "ours J", "s",
              "refined J", "s", "sparse J", "s", "peer J", "s", "best peer", "ratio", "refined", "sparse");
  std::vector<PairRow> rows;
  rows.reserve(pairs.size());
  std::unique_ptr<GlobalPlanner> planners[ours_count] = {
      make_global_planner(ours_names[0]), make_global_planner(ours_names[1]), make_global_planner(ours_names[2])};
  auto j_text = [](const PlanResult& r) { return r.feasible() ? fixed(r.cost.total, 0) : std::string("-"); };
  auto ratio_text = [](double v) { return std::isfinite(v) ? fixed(v, 3) : std::string("-"); };
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (a.only_pair && i != *a.only_pair) continue;  // the same draw, one pair of it again
    PairRow row;
    row.index = i;
    row.pair = pairs[i];
    const PlanningProblem pb = mission.problem(row.pair.start, row.pair.goal);
    for (int v = 0; v < ours_count; ++v)
      row.ours[v] = planners[v]->plan(pb, {.time_budget_s = std::max(60.0, a.pair_budget_s)});
    for (OmplPlannerKind k : {OmplPlannerKind::RrtStar, OmplPlannerKind::InformedRrtStar, OmplPlannerKind::BitStar,
                              OmplPlannerKind::RrtConnect}) {
      row.peers.push_back(run_ompl(k, pb, {a.pair_budget_s}));
      const BudgetPoint& b = row.peers.back().at.front();
      if (b.has_feasible && b.best_feasible.cost.total < row.best_peer_j) {
        row.best_peer_j = b.best_feasible.cost.total;
        row.best_peer_time_s = b.feasible_time_s;
        row.best_peer = row.peers.back().name;
      }
    }
    std::printf("%4zu %8.0f %9s %7.3f %9s %7.3f %9s %7.3f %9s %7s %-22s %7s %7s %7s\n", i,
                (row.pair.goal - row.pair.start).norm(), j_text(row.ours[0]).c_str(), row.ours[0].stats.wall_time_s,
                j_text(row.ours[1]).c_str(), row.ours[1].stats.wall_time_s, j_text(row.ours[2]).c_str(),
                row.ours[2].stats.wall_time_s, std::isfinite(row.best_peer_j) ? fixed(row.best_peer_j, 0).c_str() : "-",
                std::isfinite(row.best_peer_time_s) ? fixed(row.best_peer_time_s, 3).c_str() : "-",
                row.best_peer.empty() ? "none feasible" : row.best_peer.c_str(), ratio_text(row.ratio(0)).c_str(),
                ratio_text(row.ratio(1)).c_str(), ratio_text(row.ratio(2)).c_str());
    std::fflush(stdout);
    rows.push_back(std::move(row));
  }

  std::vector<double> peer_times;
  for (const PairRow& r : rows) {
    if (std::isfinite(r.best_peer_time_s)) peer_times.push_back(r.best_peer_time_s);
  }
  const double peer_time = interpolated_quantile(peer_times, 0.5);
  const PairSummary sums[ours_count] = {summarise(rows, 0), summarise(rows, 1), summarise(rows, 2)};
  nlohmann::json jsums = nlohmann::json::object();
  std::printf("\n%zu pairs; the best peer's path was reported at %.4f s (median; budget %gs)\n", rows.size(), peer_time,
              a.pair_budget_s);
  for (int v = 0; v < ours_count; ++v) {
    const PairSummary& m = sums[v];
    const double t = interpolated_quantile(m.times, 0.5);
    std::printf(
        "%-28s both feasible %zu, only ours %zu, only a peer %zu, neither %zu; J ratio median %s, "
        "p90 %s, worst %s; median time %.4f s (%.4f of the peer's)\n",
        ours_names[v], m.ratios.size(), m.only_ours, m.only_peer, m.neither,
        fixed(interpolated_quantile(m.ratios, 0.5), 3).c_str(), fixed(interpolated_quantile(m.ratios, 0.9), 3).c_str(),
        fixed(m.worst(), 3).c_str(), t, t / peer_time);
    jsums[ours_names[v]] = {{"both_feasible", m.ratios.size()},
                            {"only_ours_feasible", m.only_ours},
                            {"only_peer_feasible", m.only_peer},
                            {"neither_feasible", m.neither},
                            {"ratio_median", num(interpolated_quantile(m.ratios, 0.5))},
                            {"ratio_p90", num(interpolated_quantile(m.ratios, 0.9))},
                            {"ratio_worst", num(m.worst())},
                            {"median_wall_time_s", num(t)}};
  }

  if (!a.json.empty()) {
    nlohmann::json jrows = nlohmann::json::array();
    for (const PairRow& r : rows) {
      nlohmann::json jp = nlohmann::json::array();
      for (const PeerRun& p : r.peers) {
        const BudgetPoint& b = p.at.front();
        jp.push_back(
            {{"name", p.name},
             {"first_solution_s", num(p.first_solution_s)},
             {"first_feasible_s", num(p.first_feasible_s)},
             {"best_feasible_J", b.has_feasible ? num(b.best_feasible.cost.total) : nlohmann::json()},
             {"best_feasible_length_m", b.has_feasible ? num(b.best_feasible.cost.length_m) : nlohmann::json()},
             {"best_feasible_exposure_m", b.has_feasible ? num(b.best_feasible.cost.exposure_m) : nlohmann::json()},
             {"best_feasible_waypoints",
              b.has_feasible ? points_json(b.best_feasible.trajectory.points) : nlohmann::json()},
             {"best_feasible_reported_at_s", b.has_feasible ? num(b.feasible_time_s) : nlohmann::json()},
             {"latest_verdict", b.has_solution ? to_json(b.judged.verdict) : nlohmann::json()}});
      }
      jrows.push_back(
          {{"index", r.index},
           {"start", {r.pair.start.x(), r.pair.start.y(), r.pair.start.z()}},
           {"goal", {r.pair.goal.x(), r.pair.goal.y(), r.pair.goal.z()}},
           {"ours",
            {{ours_names[0], ours_json(r.ours[0])},
             {ours_names[1], ours_json(r.ours[1])},
             {ours_names[2], ours_json(r.ours[2])}}},
           {"best_feasible_peer", r.best_peer.empty() ? nlohmann::json() : nlohmann::json(r.best_peer)},
           {"best_feasible_peer_J", num(r.best_peer_j)},
           {"best_feasible_peer_reported_at_s", num(r.best_peer_time_s)},
           {"ratio",
            {{ours_names[0], num(r.ratio(0))}, {ours_names[1], num(r.ratio(1))}, {ours_names[2], num(r.ratio(2))}}},
           {"peers", jp}});
    }
    const nlohmann::json doc = {
        {"command", "bench peers --pairs"},
        {"scenario", {{"name", scenario.name}, {"source", scenario.source}}},
        {"seed", seed},
        {"pair_budget_s", a.pair_budget_s},
        {"summary", {{"pairs", rows.size()}, {"best_peer_median_reported_at_s", num(peer_time)}, {"ours", jsums}}},
        {"pairs", jrows}};
    write_file_atomically(a.json, doc.dump(2) + "\n");
    std::printf("\nwrote %s\n", a.json.c_str());
  }
  // Every configuration is held to it: a planner may answer "no path" only where no peer found one.
  for (const PairSummary& m : sums) {
    if (m.only_peer != 0) return 1;
  }
  return 0;
}

}  // namespace

int run_bench_peers(PeersArgs a, std::span<char* const>) {
  if (a.local_seeds == 0 || a.local_seeds > 1000) throw InputError("", "--local-seeds", "give 1 to 1000 seeds");
  if (a.pairs > 0 && a.local_seeds > 1) {
    throw InputError("", "--local-seeds", "--pairs compares the global planners only; it has no local part");
  }
  if (a.de_tolerance && !(*a.de_tolerance >= 0.0 && std::isfinite(*a.de_tolerance))) {
    throw InputError("", "--de-tolerance", "give a finite number >= 0");
  }
  if (a.de_memory_cr && !(*a.de_memory_cr >= 0.0 && *a.de_memory_cr <= 1.0)) {
    throw InputError("", "--de-memory-cr", "give a number in [0, 1]");
  }
  if (a.pairs > 0 && (a.de_tolerance || a.de_archive || a.de_memory_cr || a.de_give_up)) {
    throw InputError("", "--de-*", "--pairs compares the global planners only; it has no local part");
  }
  if (a.taut_pull && *a.taut_pull != "ours" && *a.taut_pull != "all" && *a.taut_pull != "none") {
    throw InputError("", "--taut-pull", "give ours, all or none");
  }
  if (a.only_pair && a.pairs == 0) throw InputError("", "--only-pair", "needs --pairs N (the draw it indexes)");
  if (a.pairs > 0 && a.taut_pull) {
    throw InputError("", "--taut-pull", "--pairs compares the global planners only; it has no local part");
  }
  if (a.pairs > 0) return run_bench_peers_pairs(a);
  if (a.budgets.empty()) throw InputError("", "--budgets", "give at least one budget");
  for (double b : a.budgets) {
    if (!(b > 0.0) || !std::isfinite(b))
      throw InputError("", "--budgets", "every budget must be a positive number of seconds");
  }
  std::sort(a.budgets.begin(), a.budgets.end());
  const Mission mission(load_scenario_argument(a.scenario));
  const Scenario& scenario = mission.scenario();
  const std::uint64_t seed = a.seed.value_or(scenario.seed);
  set_ompl_seed(static_cast<std::uint32_t>(seed));  // before any OMPL object exists
  const PlanningProblem pb = mission.problem();

  // Ours: one plan per configuration (deterministic; neither has an anytime result).
  PlanResult ours_runs[2];
  for (int v = 0; v < 2; ++v) {
    ours_runs[v] = make_global_planner(ours_names[v])->plan(pb, {.time_budget_s = std::max(60.0, a.budgets.back())});
  }
  // The paper's planner's reference is what the local comparison below flies.
  const PlanResult& ours = ours_runs[0];

  std::vector<PeerRun> peers;
  for (OmplPlannerKind k : {OmplPlannerKind::RrtStar, OmplPlannerKind::InformedRrtStar, OmplPlannerKind::BitStar,
                            OmplPlannerKind::RrtConnect}) {
    peers.push_back(run_ompl(k, pb, a.budgets));
  }

  std::printf("uavplan bench peers: %s (seed %llu), budgets", scenario.name.c_str(),
              static_cast<unsigned long long>(seed));
  for (double b : a.budgets) std::printf(" %gs", b);
  std::printf(
      "\n\nglobal planning: J of the flyable path at each budget, as \"latest / best feasible\":\n"
      "latest = the planner's best path by then (by its own straight-line J), * = our validator rejects it;\n"
      "best feasible = the cheapest path reported by then that our validator accepts\n");
  std::printf("%-24s %9s %10s %6s", "planner", "first s", "feasible s", "paths");
  for (double b : a.budgets) std::printf("  %-17s", ("J @ " + budget_label(b)).c_str());
  std::printf("\n");
  for (const PlanResult& r : ours_runs) {
    std::printf("%-24s %9.3f %10s %6d", ours_names[&r - ours_runs], r.stats.wall_time_s,
                r.feasible() ? fixed(r.stats.wall_time_s, 3).c_str() : "-", r.found() ? 1 : 0);
    for (double b : a.budgets) {
      std::string c = "-";
      if (r.found() && r.stats.wall_time_s <= b) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.0f%s / %s", r.cost.total, r.feasible() ? "" : "*",
                      r.feasible() ? fixed(r.cost.total, 0).c_str() : "-");
        c = buf;
      }
      std::printf("  %-17s", c.c_str());
    }
    std::printf("\n");
  }
  for (const PeerRun& p : peers) {
    std::printf("%-24s %9s %10s %6zu", p.name.c_str(),
                std::isfinite(p.first_solution_s) ? fixed(p.first_solution_s, 3).c_str() : "-",
                std::isfinite(p.first_feasible_s) ? fixed(p.first_feasible_s, 3).c_str() : "-", p.solutions);
    for (const BudgetPoint& b : p.at) std::printf("  %-17s", cell(b).c_str());
    std::printf("\n");
  }

  // Ratio ours / best feasible peer at each budget (below 1: ours is cheaper). Ours has no
  // anytime result: it is taken at its final J, and a budget shorter than its planning
  // time is marked '+'.
  // The best feasible peer at each budget, the same for both of ours.
  std::vector<double> best_j(a.budgets.size(), std::numeric_limits<double>::infinity());
  std::vector<std::string> best_peer_name(a.budgets.size());
  for (std::size_t i = 0; i < a.budgets.size(); ++i) {
    for (const PeerRun& p : peers) {
      const BudgetPoint& b = p.at[i];
      if (b.has_feasible && b.best_feasible.cost.total < best_j[i]) {
        best_j[i] = b.best_feasible.cost.total;
        best_peer_name[i] = p.name;
      }
    }
  }
  nlohmann::json ratios[2] = {nlohmann::json::array(), nlohmann::json::array()};
  for (int v = 0; v < 2; ++v) {
    const PlanResult& r = ours_runs[v];
    std::printf("%-24s %9s %10s %6s", v == 0 ? "improved / best feasible" : "refined / best feasible", "", "", "");
    bool any_early = false;
    for (std::size_t i = 0; i < a.budgets.size(); ++i) {
      const double best = best_j[i];
      const std::string& who = best_peer_name[i];
      const bool have = std::isfinite(best) && r.feasible();
      const bool done = r.stats.wall_time_s <= a.budgets[i];
      any_early |= have && !done;
      const double ratio = have ? r.cost.total / best : std::numeric_limits<double>::quiet_NaN();
      char buf[64];
      if (have) {
        std::snprintf(buf, sizeof buf, "%.3f%s", ratio, done ? "" : "+");
      } else {
        std::snprintf(buf, sizeof buf, "no feasible peer");
      }
      std::printf("  %-17s", buf);
      ratios[v].push_back({{"budget_s", a.budgets[i]},
                           {"best_feasible_peer", who.empty() ? nlohmann::json() : nlohmann::json(who)},
                           {"best_feasible_peer_J", num(best)},
                           {"ours_J", num(r.cost.total)},
                           {"ours_finished_within_budget", done},
                           {"ratio", num(ratio)}});
    }
    std::printf("\n");
    if (any_early) {
      std::printf("+ %s had not finished within this budget (it takes %.3f s); the ratio uses its final J\n",
                  ours_names[v], r.stats.wall_time_s);
    }
  }
  std::printf(
      "verdicts on each planner's latest path at %s (OMPL cannot honour the turn limit, l_min,\n"
      "the fillets or the range; every verdict is in the JSON):\n",
      budget_label(a.budgets.back()).c_str());
  for (const PeerRun& p : peers) {
    const BudgetPoint& last = p.at.back();
    std::printf("  %-22s %s\n", p.name.c_str(),
                last.has_solution ? verdict_text(last.judged.verdict).c_str() : "no path");
  }

  // Local: the first pop-up as `uavplan run` poses it, for each seed asked.
  nlohmann::json local = nullptr;
  nlohmann::json local_seeds = nullptr;
  std::printf("\nlocal replanning: ");
  std::vector<LocalComparison> comparisons;
  DeLocalReplannerOptions ours_de;
  if (a.de_tolerance) ours_de.de.tolerance = *a.de_tolerance;
  if (a.de_archive) ours_de.de.archive = *a.de_archive;
  if (a.de_memory_cr) ours_de.de.shade_memory_cr = *a.de_memory_cr;
  if (a.de_give_up) ours_de.give_up_generations = *a.de_give_up;
  if (a.taut_pull) ours_de.taut_pull = *a.taut_pull != "none";
  const bool peers_pull = a.taut_pull == "all";
  for (std::size_t s = 0; s < a.local_seeds && ours.found(); ++s) {
    const std::unique_ptr<CapturedLocalProblem> captured =
        capture_first_local_problem(scenario, mission.map(), ours.trajectory.points, seed + s);
    if (!captured) break;  // the flight's pop-ups do not depend on the seed
    const LocalProblem lp = captured->problem();
    comparisons.push_back(compare_local(lp, ours_de, peers_pull));
    if (s == 0) {
      print_local(comparisons.front(), lp);
      local = local_json(comparisons.front(), lp);
    }
  }
  if (comparisons.empty()) {
    std::printf("no local replanning happens in this scenario's flight (no pop-up touched the plan)\n");
  } else if (a.local_seeds > 1) {
    local_seeds = print_local_seeds(comparisons, seed);
  }

  if (!a.json.empty()) {
    nlohmann::json jp = nlohmann::json::array();
    for (const PeerRun& p : peers) {
      nlohmann::json at = nlohmann::json::array();
      for (const BudgetPoint& b : p.at) {
        at.push_back(
            {{"budget_s", b.budget_s},
             {"has_solution", b.has_solution},
             {"latest", b.has_solution ? nlohmann::json{{"reported_at_s", num(b.time_s)},
                                                        {"J", num(b.judged.cost.total)},
                                                        {"length_m", num(b.judged.cost.length_m)},
                                                        {"feasible", b.judged.feasible()},
                                                        {"waypoints", b.judged.trajectory.size()},
                                                        {"violations", violation_counts(b.judged.verdict)},
                                                        {"verdict", to_json(b.judged.verdict)}}
                                       : nlohmann::json()},
             {"best_feasible", b.has_feasible ? nlohmann::json{{"reported_at_s", num(b.feasible_time_s)},
                                                               {"J", num(b.best_feasible.cost.total)},
                                                               {"length_m", num(b.best_feasible.cost.length_m)},
                                                               {"waypoints", b.best_feasible.trajectory.size()}}
                                              : nlohmann::json()}});
      }
      jp.push_back({{"name", p.name},
                    {"status", std::string(to_string(p.status))},
                    {"solutions", p.solutions},
                    {"first_solution_s", num(p.first_solution_s)},
                    {"first_feasible_s", num(p.first_feasible_s)},
                    {"at_budget", at}});
    }
    const nlohmann::json doc = {
        {"command", "bench peers"},
        {"scenario", {{"name", scenario.name}, {"source", scenario.source}}},
        {"seed", seed},
        {"budgets_s", a.budgets},
        {"global",
         {{"ours", {{"name", ours_names[0]}, {"result", to_json(ours)}, {"feasible", ours.feasible()}}},
          {"ours_refined",
           {{"name", ours_names[1]}, {"result", to_json(ours_runs[1])}, {"feasible", ours_runs[1].feasible()}}},
          {"peers", jp},
          {"ratio_ours_to_best_feasible_peer", ratios[0]},
          {"ratio_refined_to_best_feasible_peer", ratios[1]}}},
        {"local", local},
        {"local_seeds", local_seeds}};
    write_file_atomically(a.json, doc.dump(2) + "\n");
    std::printf("\nwrote %s\n", a.json.c_str());
  }
  return ours.feasible() ? 0 : 1;
}

}  // namespace uavplan::cli
