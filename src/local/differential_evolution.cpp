#include "uavplan/local/differential_evolution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "uavplan/core/deadline.hpp"

namespace uavplan {

std::string_view to_string(DeStopReason reason) noexcept {
  switch (reason) {
    case DeStopReason::Converged: return "converged";
    case DeStopReason::Stalled: return "stalled";
    case DeStopReason::GenerationLimit: return "generation limit";
    case DeStopReason::TimeBudget: return "time budget";
    case DeStopReason::GaveUp: return "gave up";
  }
  return "unknown";
}

std::size_t DeRandom::below(std::size_t n) noexcept {
  const auto range = static_cast<std::uint64_t>(n);
  // Draws under `limit` split evenly into `range` classes; the rest are redrawn.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t draw = engine_();
  while (draw >= limit) draw = engine_();
  return static_cast<std::size_t>(draw % range);
}

double DeRandom::normal(double mean, double sd) noexcept {
  const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
  const double u2 = uniform();
  return mean + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double DeRandom::cauchy(double location, double scale) noexcept {
  return location + scale * std::tan(std::numbers::pi * (uniform() - 0.5));
}

std::string_view to_string(DeStrategy strategy) noexcept {
  switch (strategy) {
    case DeStrategy::RandOneBin: return "rand1bin";
    case DeStrategy::JDE: return "jde";
    case DeStrategy::Shade: return "shade";
  }
  return "unknown";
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

DifferentialEvolution::DifferentialEvolution(std::vector<double> lower, std::vector<double> upper, DeOptions options)
    : lower_(std::move(lower)), upper_(std::move(upper)), options_(options) {
  if (lower_.empty() || lower_.size() != upper_.size()) {
    throw std::invalid_argument(
        "differential evolution: lower and upper bounds must be non-empty "
        "and of the same dimension");
  }
  for (std::size_t j = 0; j < lower_.size(); ++j) {
    if (!std::isfinite(lower_[j]) || !std::isfinite(upper_[j]) || lower_[j] > upper_[j]) {
      throw std::invalid_argument("differential evolution: bound " + std::to_string(j) +
                                  " must be finite with lower <= upper");
    }
  }
  if (options_.population < 4) { throw std::invalid_argument("differential evolution: population must be at least 4"); }
  if (!(options_.scale_factor > 0.0 && options_.scale_factor <= 2.0)) {
    throw std::invalid_argument("differential evolution: F must be in (0, 2]");
  }
  if (!(options_.crossover_rate >= 0.0 && options_.crossover_rate <= 1.0)) {
    throw std::invalid_argument("differential evolution: CR must be in [0, 1]");
  }
  if (!(options_.tolerance >= 0.0) || !(options_.convergence_floor >= 0.0)) {
    throw std::invalid_argument("differential evolution: tolerance and floor must be >= 0");
  }
  if (!(options_.shade_memory_f > 0.0 && options_.shade_memory_f <= 1.0) ||
      !(options_.shade_memory_cr >= 0.0 && options_.shade_memory_cr <= 1.0)) {
    throw std::invalid_argument("differential evolution: SHADE's starting F must be in (0, 1] and CR in [0, 1]");
  }
  if (!(options_.stall_improvement >= 0.0)) {
    throw std::invalid_argument("differential evolution: stall_improvement must be >= 0");
  }
  if (!(options_.time_budget_s > 0.0)) {
    throw std::invalid_argument("differential evolution: time budget must be > 0");
  }
}

DeResult DifferentialEvolution::minimise(const Objective& f, std::span<const std::vector<double>> initial) {
  const BoundedObjective bounded = [&f](std::span<const double> x, double) { return f(x); };
  return minimise(bounded, initial);
}

DeResult DifferentialEvolution::minimise(const BoundedObjective& f, std::span<const std::vector<double>> initial) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed_s = [&t0] { return seconds_since(t0); };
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
      x[j] = given ? std::clamp(initial[i][j], lower_[j], upper_[j]) : rng.uniform(lower_[j], upper_[j]);
    }
  }
  for (std::size_t i = 0; i < np; ++i) {
    costs_[i] = sanitise(f(std::span<const double>(&members_[i * dim], dim), inf));
  }
  result.evaluations = np;

  const bool adaptive = options_.strategy != DeStrategy::RandOneBin;
  member_f_.assign(adaptive ? np : 0, options_.scale_factor);
  member_cr_.assign(adaptive ? np : 0, options_.crossover_rate);
  const bool shade = options_.strategy == DeStrategy::Shade;
  history_f_.assign(shade ? np : 0, options_.shade_memory_f);
  history_cr_.assign(shade ? np : 0, options_.shade_memory_cr);
  success_f_.clear();
  success_cr_.clear();
  success_gain_.clear();
  success_f_.reserve(np);
  success_cr_.reserve(np);
  success_gain_.reserve(np);
  ranked_.resize(np);
  archive_.assign(shade && options_.archive ? np * dim : 0, 0.0);
  archived_ = 0;
  std::size_t history_slot = 0;
  // current-to-pbest picks its guide among the best p x NP members (at least two).
  const std::size_t pbest = std::max<std::size_t>(2, std::size_t(std::ceil(0.1 * double(np))));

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
      const double step = options_.stall_improvement * std::max(std::abs(best_ref), options_.convergence_floor);
      if (best_now < best_ref - step || (std::isinf(best_ref) && std::isfinite(best_now))) {
        best_ref = best_now;
        improved_at = result.generations;
      } else if (result.generations - improved_at >= options_.stall_generations) {
        result.stop_reason = DeStopReason::Stalled;
        break;
      }
    }
    if (result.generations >= options_.max_generations) break;
    if (options_.give_up && result.generations > 0 && options_.give_up(result.generations)) {
      result.stop_reason = DeStopReason::GaveUp;
      break;
    }
    if (shade) {
      std::iota(ranked_.begin(), ranked_.end(), std::size_t{0});
      std::partial_sort(ranked_.begin(), ranked_.begin() + std::ptrdiff_t(pbest), ranked_.end(),
                        [this](std::size_t a, std::size_t b) { return costs_[a] < costs_[b]; });
      success_f_.clear();
      success_cr_.clear();
      success_gain_.clear();
    }
    std::size_t done = 0;
    for (std::size_t i = 0; i < np && !out_of_time; ++i, ++done) {
      const Control c = control(rng, i);
      make_trial(rng, i, c, pbest);
      const double cost = sanitise(f(std::span<const double>(trial_), costs_[i]));
      ++result.evaluations;
      if (cost <= costs_[i]) {  // eq. 18
        if (shade && cost < costs_[i]) {
          success_f_.push_back(c.f);
          success_cr_.push_back(c.cr);
          const double gain = costs_[i] - cost;
          success_gain_.push_back(std::isfinite(gain) ? std::min(gain, 1e100) : 1e100);  // the sum stays finite
        }
        if (!archive_.empty() && cost < costs_[i]) archive_parent(rng, i);
        std::copy(trial_.begin(), trial_.end(), members_.begin() + std::ptrdiff_t(i * dim));
        costs_[i] = cost;
        if (adaptive) {
          member_f_[i] = c.f;
          member_cr_[i] = c.cr;
        }
      }
      out_of_time = elapsed_s() >= options_.time_budget_s || options_.stop.stop_requested();
    }
    if (done == np) ++result.generations;
    if (shade && update_history(history_slot)) history_slot = (history_slot + 1) % np;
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

DifferentialEvolution::Control DifferentialEvolution::control(DeRandom& rng, std::size_t i) const noexcept {
  switch (options_.strategy) {
    case DeStrategy::RandOneBin: return {options_.scale_factor, options_.crossover_rate};
    case DeStrategy::JDE: {
      // Brest et al.: tau1 = tau2 = 0.1, F in [0.1, 1]. Two draws always, so the stream
      // does not depend on the branch taken.
      const double rf = rng.uniform(), f_new = 0.1 + 0.9 * rng.uniform();
      const double rc = rng.uniform(), cr_new = rng.uniform();
      return {rf < 0.1 ? f_new : member_f_[i], rc < 0.1 ? cr_new : member_cr_[i]};
    }
    case DeStrategy::Shade: {
      const std::size_t r = rng.below(history_f_.size());
      const double cr = std::clamp(rng.normal(history_cr_[r], 0.1), 0.0, 1.0);
      double f = rng.cauchy(history_f_[r], 0.1);
      for (int tries = 0; f <= 0.0 && tries < 16; ++tries) f = rng.cauchy(history_f_[r], 0.1);
      return {std::clamp(f, 0.05, 1.0), cr};
    }
  }
  return {options_.scale_factor, options_.crossover_rate};
}

void DifferentialEvolution::make_trial(DeRandom& rng, std::size_t i, const Control& c, std::size_t pbest) noexcept {
  const std::size_t np = options_.population;
  const std::size_t dim = lower_.size();
  const double* xi = &members_[i * dim];
  std::size_t p1, p2, p3;
  do p1 = rng.below(np);
  while (p1 == i);
  do p2 = rng.below(np);
  while (p2 == i || p2 == p1);
  const bool to_pbest = options_.strategy == DeStrategy::Shade;
  const double* x3 = nullptr;
  if (!archive_.empty()) {
    // SHADE draws X_p3 from the population and the archive, distinct from i and p2. p1,
    // drawn above for rand/1, is no term of current-to-pbest's vector, so p3 may equal it.
    do p3 = rng.below(np + archived_);
    while (p3 == i || p3 == p2);
    x3 = p3 < np ? &members_[p3 * dim] : &archive_[(p3 - np) * dim];
  } else {
    do p3 = rng.below(np);
    while (p3 == i || p3 == p1 || p3 == p2);
    x3 = &members_[p3 * dim];
  }
  // rand/1: V = X_p1 + F (X_p2 - X_p3), eq. 16. current-to-pbest/1:
  // V = X_i + F (X_pbest - X_i) + F (X_p2 - X_p3); its base vector is X_i.
  const double* guide = to_pbest ? &members_[ranked_[rng.below(pbest)] * dim] : nullptr;
  const double* base = to_pbest ? xi : &members_[p1 * dim];
  const double* x2 = &members_[p2 * dim];
  const std::size_t forced = rng.below(dim);
  for (std::size_t j = 0; j < dim; ++j) {
    // Eq. 17: take the mutant's component with probability CR, and always at `forced`.
    // One uniform draw per component whatever the branch, so the stream stays aligned.
    const bool take = rng.uniform() <= c.cr || j == forced;
    if (!take) {
      trial_[j] = xi[j];
      continue;
    }
    double v = base[j] + c.f * (x2[j] - x3[j]);
    if (to_pbest) v += c.f * (guide[j] - xi[j]);
    if (v < lower_[j]) {
      v = lower_[j] + rng.uniform() * (base[j] - lower_[j]);
    } else if (v > upper_[j]) {
      v = upper_[j] - rng.uniform() * (upper_[j] - base[j]);
    }
    trial_[j] = v;
  }
}

void DifferentialEvolution::archive_parent(DeRandom& rng, std::size_t i) noexcept {
  const std::size_t dim = lower_.size();
  const std::size_t capacity = archive_.size() / dim;
  const std::size_t slot = archived_ < capacity ? archived_++ : rng.below(capacity);
  std::copy_n(members_.begin() + std::ptrdiff_t(i * dim), dim, archive_.begin() + std::ptrdiff_t(slot * dim));
}

bool DifferentialEvolution::update_history(std::size_t slot) noexcept {
  if (success_gain_.empty()) return false;
  const double total = std::accumulate(success_gain_.begin(), success_gain_.end(), 0.0);
  double cr = 0.0, f2 = 0.0, f1 = 0.0;
  for (std::size_t s = 0; s < success_gain_.size(); ++s) {
    const double w = total > 0.0 ? success_gain_[s] / total : 1.0 / double(success_gain_.size());
    cr += w * success_cr_[s];
    f2 += w * success_f_[s] * success_f_[s];
    f1 += w * success_f_[s];
  }
  history_cr_[slot] = cr;
  history_f_[slot] = f1 > 0.0 ? f2 / f1 : history_f_[slot];  // Lehmer mean
  return true;
}

}  // namespace uavplan
