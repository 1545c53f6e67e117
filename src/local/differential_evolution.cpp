#include "uavplan/local/differential_evolution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace uavplan {

std::string_view to_string(DeStopReason reason) noexcept {
  switch (reason) {
    case DeStopReason::Converged: return "converged";
    case DeStopReason::Stalled: return "stalled";
    case DeStopReason::GenerationLimit: return "generation limit";
    case DeStopReason::TimeBudget: return "time budget";
  }
  return "unknown";
}

std::size_t DeRandom::below(std::size_t n) noexcept {
  const auto range = static_cast<std::uint64_t>(n);
  // Draws under `limit` split evenly into `range` classes; the rest are redrawn.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t draw = engine_();
  while (draw >= limit) draw = engine_();
  return static_cast<std::size_t>(draw % range);
}

namespace {

double sanitise(double cost) noexcept { return std::isnan(cost) ? std::numeric_limits<double>::infinity() : cost; }

/// The convergence test of DeOptions::tolerance over the population's costs.
bool converged(std::span<const double> costs, const DeOptions& o) noexcept {
  double mean = 0.0;
  for (double c : costs) mean += c;
  mean /= double(costs.size());
  if (!std::isfinite(mean)) return false;
  double var = 0.0;
  for (double c : costs) var += (c - mean) * (c - mean);
  const double std_dev = std::sqrt(var / double(costs.size()));
  return std_dev <= o.tolerance * std::max(std::abs(mean), o.convergence_floor);
}

}  // namespace

DifferentialEvolution::DifferentialEvolution(std::vector<double> lower, std::vector<double> upper,
                                             DeOptions options)
    : lower_(std::move(lower)), upper_(std::move(upper)), options_(options) {
  if (lower_.empty() || lower_.size() != upper_.size()) {
    throw std::invalid_argument("differential evolution: lower and upper bounds must be non-empty "
                                "and of the same dimension");
  }
  for (std::size_t j = 0; j < lower_.size(); ++j) {
    if (!std::isfinite(lower_[j]) || !std::isfinite(upper_[j]) || lower_[j] > upper_[j]) {
      throw std::invalid_argument("differential evolution: bound " + std::to_string(j) +
                                  " must be finite with lower <= upper");
    }
  }
  if (options_.population < 4) {
    throw std::invalid_argument("differential evolution: population must be at least 4");
  }
  if (!(options_.scale_factor > 0.0 && options_.scale_factor <= 2.0)) {
    throw std::invalid_argument("differential evolution: F must be in (0, 2]");
  }
  if (!(options_.crossover_rate >= 0.0 && options_.crossover_rate <= 1.0)) {
    throw std::invalid_argument("differential evolution: CR must be in [0, 1]");
  }
  if (!(options_.tolerance >= 0.0) || !(options_.convergence_floor >= 0.0)) {
    throw std::invalid_argument("differential evolution: tolerance and floor must be >= 0");
  }
  if (!(options_.stall_improvement >= 0.0)) {
    throw std::invalid_argument("differential evolution: stall_improvement must be >= 0");
  }
  if (!(options_.time_budget_s > 0.0)) {
    throw std::invalid_argument("differential evolution: time budget must be > 0");
  }
}

DeResult DifferentialEvolution::minimise(const Objective& f,
                                         std::span<const std::vector<double>> initial) {
  const BoundedObjective bounded = [&f](std::span<const double> x, double) { return f(x); };
  return minimise(bounded, initial);
}

DeResult DifferentialEvolution::minimise(const BoundedObjective& f,
                                         std::span<const std::vector<double>> initial) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed_s = [&t0] {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  const std::size_t np = options_.population;
  const std::size_t dim = lower_.size();
  const double inf = std::numeric_limits<double>::infinity();
  DeRandom rng(options_.seed);
  members_.assign(np * dim, 0.0);
  costs_.assign(np, inf);
  trial_.assign(dim, 0.0);

  DeResult result;
  // Algorithm 1, lines 2-5: uniform members; the caller's first, clamped into the box.
  for (std::size_t i = 0; i < np; ++i) {
    double* x = &members_[i * dim];
    const bool given = i < initial.size() && initial[i].size() == dim;
    for (std::size_t j = 0; j < dim; ++j) {
      x[j] = given ? std::clamp(initial[i][j], lower_[j], upper_[j])
                   : rng.uniform(lower_[j], upper_[j]);
    }
  }
  for (std::size_t i = 0; i < np; ++i) {
    costs_[i] = sanitise(f(std::span<const double>(&members_[i * dim], dim), inf));
  }
  result.evaluations = np;

  const double F = options_.scale_factor;
  const double CR = options_.crossover_rate;
  bool out_of_time = false;
  result.stop_reason = DeStopReason::GenerationLimit;
  double best_ref = *std::min_element(costs_.begin(), costs_.end());
  std::size_t improved_at = 0;
  while (true) {
    if (converged(costs_, options_)) {
      result.stop_reason = DeStopReason::Converged;
      break;
    }
    if (options_.stall_generations > 0) {
      const double best_now = *std::min_element(costs_.begin(), costs_.end());
      const double step = options_.stall_improvement *
                          std::max(std::abs(best_ref), options_.convergence_floor);
      if (best_now < best_ref - step || (std::isinf(best_ref) && std::isfinite(best_now))) {
        best_ref = best_now;
        improved_at = result.generations;
      } else if (result.generations - improved_at >= options_.stall_generations) {
        result.stop_reason = DeStopReason::Stalled;
        break;
      }
    }
    if (result.generations >= options_.max_generations) break;
    std::size_t done = 0;
    for (std::size_t i = 0; i < np && !out_of_time; ++i, ++done) {
      std::size_t p1, p2, p3;
      do p1 = rng.below(np); while (p1 == i);
      do p2 = rng.below(np); while (p2 == i || p2 == p1);
      do p3 = rng.below(np); while (p3 == i || p3 == p1 || p3 == p2);
      const double* xi = &members_[i * dim];
      const double* x1 = &members_[p1 * dim];
      const double* x2 = &members_[p2 * dim];
      const double* x3 = &members_[p3 * dim];
      const std::size_t forced = rng.below(dim);
      for (std::size_t j = 0; j < dim; ++j) {
        // Eq. 17: take the mutant's component with probability CR, and always at `forced`.
        // One uniform draw per component whatever the branch, so the stream stays aligned.
        const bool take = rng.uniform() <= CR || j == forced;
        if (!take) {
          trial_[j] = xi[j];
          continue;
        }
        double v = x1[j] + F * (x2[j] - x3[j]);  // eq. 16
        if (v < lower_[j]) {
          v = lower_[j] + rng.uniform() * (x1[j] - lower_[j]);
        } else if (v > upper_[j]) {
          v = upper_[j] - rng.uniform() * (upper_[j] - x1[j]);
        }
        trial_[j] = v;
      }
      const double cost = sanitise(f(std::span<const double>(trial_), costs_[i]));
      ++result.evaluations;
      if (cost <= costs_[i]) {  // eq. 18
        std::copy(trial_.begin(), trial_.end(), members_.begin() + std::ptrdiff_t(i * dim));
        costs_[i] = cost;
      }
      out_of_time = elapsed_s() >= options_.time_budget_s || options_.stop.stop_requested();
    }
    if (done == np) ++result.generations;
    if (out_of_time) {
      result.stop_reason = DeStopReason::TimeBudget;
      break;
    }
  }

  const auto best = std::size_t(std::min_element(costs_.begin(), costs_.end()) - costs_.begin());
  result.best.assign(members_.begin() + std::ptrdiff_t(best * dim),
                     members_.begin() + std::ptrdiff_t((best + 1) * dim));
  result.best_cost = costs_[best];
  result.population = members_;
  result.costs = costs_;
  result.wall_time_s = elapsed_s();
  return result;
}

}  // namespace uavplan
