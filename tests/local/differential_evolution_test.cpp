#include "uavplan/local/differential_evolution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace uavplan {
namespace {

double sphere(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s;
}

double rosenbrock(std::span<const double> x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  }
  return s;
}

double rastrigin(std::span<const double> x) {
  double s = 10.0 * double(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
  return s;
}

double ackley(std::span<const double> x) {
  double sq = 0.0, cs = 0.0;
  for (double v : x) {
    sq += v * v;
    cs += std::cos(2.0 * std::numbers::pi * v);
  }
  const double n = double(x.size());
  return -20.0 * std::exp(-0.2 * std::sqrt(sq / n)) - std::exp(cs / n) + 20.0 + std::numbers::e;
}

DifferentialEvolution make(std::size_t dim, double lo, double hi, DeOptions o) {
  return DifferentialEvolution(std::vector<double>(dim, lo), std::vector<double>(dim, hi), o);
}

TEST(DifferentialEvolution, SphereReachesZero) {
  DeOptions o;  // Table 1's F and CR
  o.max_generations = 1500;
  auto de = make(10, -5.0, 5.0, o);
  const DeResult r = de.minimise(sphere);
  EXPECT_LT(r.best_cost, 1e-6);
  for (double v : r.best) EXPECT_NEAR(v, 0.0, 1e-3);
  EXPECT_NEAR(sphere(r.best), r.best_cost, 1e-15);
}

TEST(DifferentialEvolution, RosenbrockFindsTheValley) {
  DeOptions o;
  o.scale_factor = 0.7;
  o.crossover_rate = 0.9;  // Rosenbrock is not separable: a high CR moves variables together
  o.max_generations = 3000;
  auto de = make(4, -5.0, 10.0, o);
  const DeResult r = de.minimise(rosenbrock);
  EXPECT_LT(r.best_cost, 1e-6);
  for (double v : r.best) EXPECT_NEAR(v, 1.0, 1e-2);
}

TEST(DifferentialEvolution, RastriginEscapesLocalMinima) {
  DeOptions o;
  o.scale_factor = 0.5;
  o.crossover_rate = 0.1;  // separable: a low CR searches coordinate-wise
  o.max_generations = 2000;
  auto de = make(5, -5.12, 5.12, o);
  const DeResult r = de.minimise(rastrigin);
  EXPECT_LT(r.best_cost, 1e-6);
  for (double v : r.best) EXPECT_NEAR(v, 0.0, 1e-3);
}

TEST(DifferentialEvolution, AckleyReachesZero) {
  DeOptions o;
  o.scale_factor = 0.5;
  o.max_generations = 2000;
  auto de = make(10, -32.768, 32.768, o);
  const DeResult r = de.minimise(ackley);
  EXPECT_LT(r.best_cost, 1e-4);
  for (double v : r.best) EXPECT_NEAR(v, 0.0, 1e-4);
}

TEST(DifferentialEvolution, SameSeedSameSearch) {
  DeOptions o;
  o.max_generations = 50;
  o.seed = 42;
  auto a = make(6, -5.0, 5.0, o);
  auto b = make(6, -5.0, 5.0, o);
  const DeResult ra = a.minimise(rastrigin);
  const DeResult rb = b.minimise(rastrigin);
  EXPECT_EQ(ra.best, rb.best);
  EXPECT_EQ(ra.best_cost, rb.best_cost);
  EXPECT_EQ(ra.population, rb.population);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
  // The same optimiser object gives the same answer again (no state leaks between runs).
  EXPECT_EQ(a.minimise(rastrigin).population, ra.population);
}

TEST(DifferentialEvolution, DifferentSeedDifferentSearch) {
  DeOptions o;
  o.max_generations = 20;
  o.seed = 1;
  auto a = make(6, -5.0, 5.0, o);
  o.seed = 2;
  auto b = make(6, -5.0, 5.0, o);
  EXPECT_NE(a.minimise(rastrigin).population, b.minimise(rastrigin).population);
}

TEST(DifferentialEvolution, StopsOnConvergence) {
  DeOptions o;
  o.tolerance = 0.01;
  o.convergence_floor = 1.0;  // absolute: std(costs) <= 0.01
  o.max_generations = 100'000;
  auto de = make(3, -5.0, 5.0, o);
  const DeResult r = de.minimise(sphere);
  EXPECT_EQ(r.stop_reason, DeStopReason::Converged);
  EXPECT_LT(r.generations, o.max_generations);
  EXPECT_LT(r.best_cost, 0.05);
}

TEST(DifferentialEvolution, ConstantObjectiveConvergesAtOnce) {
  auto de = make(4, -1.0, 1.0, DeOptions{});
  const DeResult r = de.minimise([](std::span<const double>) { return 7.0; });
  EXPECT_EQ(r.stop_reason, DeStopReason::Converged);
  EXPECT_EQ(r.generations, 0u);
  EXPECT_EQ(r.best_cost, 7.0);
}

TEST(DifferentialEvolution, StopsWhenTheBestStalls) {
  DeOptions o;
  o.stall_generations = 25;
  o.max_generations = 100'000;
  auto de = make(2, -1.0, 1.0, o);
  // A plateau: nothing ever improves on the initial best.
  const DeResult r = de.minimise([](std::span<const double>) { return 1.0 + 0.0; });
  EXPECT_NE(r.stop_reason, DeStopReason::GenerationLimit);
  DeOptions s = o;
  s.tolerance = 0.0;  // spread test off: only the stall rule can stop a rugged search
  auto rugged = make(5, -5.12, 5.12, s);
  const DeResult q = rugged.minimise(rastrigin);
  EXPECT_EQ(q.stop_reason, DeStopReason::Stalled);
  EXPECT_LT(q.generations, s.max_generations);
}

TEST(DifferentialEvolution, StopsAtGenerationLimit) {
  DeOptions o;
  o.max_generations = 7;
  o.population = 10;
  auto de = make(5, -5.0, 5.0, o);
  const DeResult r = de.minimise(rastrigin);
  EXPECT_EQ(r.stop_reason, DeStopReason::GenerationLimit);
  EXPECT_EQ(r.generations, 7u);
  EXPECT_EQ(r.evaluations, 10u * 8u);  // initial population + 7 generations
}

TEST(DifferentialEvolution, TheCallersGiveUpEndsTheRunAtTheGenerationItNames) {
  DeOptions o;
  o.max_generations = 50;
  o.population = 10;
  std::vector<std::size_t> asked;
  o.give_up = [&asked](std::size_t generations) {
    asked.push_back(generations);
    return generations >= 7;
  };
  auto de = make(5, -5.0, 5.0, o);
  const DeResult r = de.minimise(rastrigin);
  EXPECT_EQ(r.stop_reason, DeStopReason::GaveUp);
  EXPECT_EQ(to_string(r.stop_reason), "gave up");
  EXPECT_EQ(r.generations, 7u);
  EXPECT_EQ(r.evaluations, 10u * 8u);                                 // initial population + 7 generations
  EXPECT_EQ(asked, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7}));  // once a generation, none before the first
  // A give-up that never answers yes leaves the run as it was without one.
  DeOptions never = o;
  never.give_up = [](std::size_t) { return false; };
  DeOptions none = o;
  none.give_up = {};
  auto a = make(5, -5.0, 5.0, never);
  auto b = make(5, -5.0, 5.0, none);
  const DeResult ra = a.minimise(rastrigin), rb = b.minimise(rastrigin);
  EXPECT_EQ(ra.stop_reason, DeStopReason::GenerationLimit);
  EXPECT_EQ(ra.generations, 50u);
  EXPECT_EQ(ra.best, rb.best);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
}

TEST(DifferentialEvolution, StopsOnTimeBudget) {
  DeOptions o;
  o.time_budget_s = 0.02;
  o.max_generations = 1'000'000;
  o.population = 8;
  auto de = make(5, -5.0, 5.0, o);
  const auto slow = [](std::span<const double> x) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    return rastrigin(x);
  };
  const DeResult r = de.minimise(slow);
  EXPECT_EQ(r.stop_reason, DeStopReason::TimeBudget);
  EXPECT_GE(r.wall_time_s, 0.02);
  EXPECT_LT(r.wall_time_s, 1.0 * UAVPLAN_TEST_TIME_SCALE);  // a bound, scaled for slow builds
  EXPECT_TRUE(std::isfinite(r.best_cost));
  EXPECT_NEAR(rastrigin(r.best), r.best_cost, 1e-12);
}

TEST(DifferentialEvolution, EveryCandidateStaysInTheBox) {
  DeOptions wide;
  wide.scale_factor = 1.5;  // large steps push mutants out of the box often
  wide.max_generations = 100;
  DeOptions archived;  // SHADE's archive: difference vectors from replaced parents too
  archived.strategy = DeStrategy::Shade;
  archived.archive = true;
  archived.max_generations = 200;
  for (const DeOptions& o : {wide, archived}) {
    SCOPED_TRACE(std::string(to_string(o.strategy)));
    const std::vector<double> lo{-1.0, 0.0, 10.0}, hi{1.0, 0.5, 20.0};
    DifferentialEvolution de(lo, hi, o);
    bool outside = false;
    const auto f = [&](std::span<const double> x) {
      for (std::size_t j = 0; j < x.size(); ++j) outside |= x[j] < lo[j] || x[j] > hi[j];
      // Minimum outside the box (at -5, 5, 0): the search presses against the faces.
      return std::pow(x[0] + 5, 2) + std::pow(x[1] - 5, 2) + x[2] * x[2];
    };
    const DeResult r = de.minimise(f);
    EXPECT_FALSE(outside);
    EXPECT_NEAR(r.best[0], -1.0, 1e-2);
    EXPECT_NEAR(r.best[1], 0.5, 1e-2);
    EXPECT_NEAR(r.best[2], 10.0, 1e-2);
  }
}

TEST(DifferentialEvolution, InitialMembersAreUsedAndClamped) {
  DeOptions o;
  o.max_generations = 0;
  auto de = make(3, -5.0, 5.0, o);
  const std::vector<std::vector<double>> seeds{{0.0, 0.0, 0.0}, {100.0, -100.0, 0.0}};
  const DeResult r = de.minimise(sphere, seeds);
  EXPECT_EQ(r.best_cost, 0.0);
  EXPECT_EQ(r.population[3], 5.0);
  EXPECT_EQ(r.population[4], -5.0);
}

TEST(DifferentialEvolution, NanCostsNeverWin) {
  DeOptions o;
  o.max_generations = 30;
  auto de = make(2, -1.0, 1.0, o);
  const DeResult r = de.minimise([](std::span<const double> x) {
    return x[0] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : x[0] * x[0] + x[1] * x[1];
  });
  EXPECT_TRUE(std::isfinite(r.best_cost));
  EXPECT_LE(r.best[0], 0.0);
}

TEST(DifferentialEvolution, BoundedObjectiveMayStopEarly) {
  // An objective that gives up above the cutoff must reach the same optimum.
  DeOptions o;
  o.max_generations = 300;
  auto full = make(4, -5.0, 5.0, o);
  auto early = make(4, -5.0, 5.0, o);
  const DifferentialEvolution::BoundedObjective cut = [](std::span<const double> x, double cutoff) {
    double s = 0.0;
    for (double v : x) {
      s += v * v;
      if (s > cutoff) return s;
    }
    return s;
  };
  const DeResult a = full.minimise(sphere);
  const DeResult b = early.minimise(cut);
  EXPECT_EQ(a.best, b.best);  // same decisions, so the same search
}

TEST(DifferentialEvolution, RejectsBadConfiguration) {
  EXPECT_THROW(DifferentialEvolution({}, {}), std::invalid_argument);
  EXPECT_THROW(DifferentialEvolution({0.0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(DifferentialEvolution({1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(DifferentialEvolution({0.0}, {std::numeric_limits<double>::infinity()}), std::invalid_argument);
  DeOptions o;
  o.population = 3;
  EXPECT_THROW(DifferentialEvolution({0.0}, {1.0}, o), std::invalid_argument);
  o = DeOptions{};
  o.crossover_rate = 1.5;
  EXPECT_THROW(DifferentialEvolution({0.0}, {1.0}, o), std::invalid_argument);
}

constexpr DeStrategy all_strategies[] = {DeStrategy::RandOneBin, DeStrategy::JDE, DeStrategy::Shade};

TEST(DifferentialEvolution, AdaptiveVariantsReachKnownMinima) {
  DeOptions jde, shade, archived;
  jde.strategy = DeStrategy::JDE;
  shade.strategy = archived.strategy = DeStrategy::Shade;
  archived.archive = true;  // SHADE's archive: difference vectors from replaced parents too
  archived.seed = 5;
  for (DeOptions o : {jde, shade, archived}) {
    SCOPED_TRACE(std::string(to_string(o.strategy)) + (o.archive ? " with the archive" : ""));
    o.max_generations = 1500;
    auto sphere_de = make(10, -5.0, 5.0, o);
    const DeResult s = sphere_de.minimise(sphere);
    EXPECT_LT(s.best_cost, 1e-6);
    EXPECT_NEAR(sphere(s.best), s.best_cost, 1e-15);
    // Rosenbrock needs a high CR, which the fixed Table 1 rule (CR 0.2) does not have:
    // the adaptive variants must find it themselves.
    o.max_generations = 3000;
    auto rosen_de = make(4, -5.0, 10.0, o);
    const DeResult r = rosen_de.minimise(rosenbrock);
    EXPECT_LT(r.best_cost, 1e-6);
    for (double v : r.best) EXPECT_NEAR(v, 1.0, 1e-2);
  }
}

TEST(DifferentialEvolution, EachStrategyIsDeterministicAndDistinct) {
  std::vector<std::vector<double>> populations;
  for (DeStrategy strategy : all_strategies) {
    DeOptions o;
    o.strategy = strategy;
    o.max_generations = 30;
    o.seed = 9;
    auto a = make(6, -5.0, 5.0, o);
    auto b = make(6, -5.0, 5.0, o);
    const DeResult ra = a.minimise(rastrigin);
    EXPECT_EQ(ra.population, b.minimise(rastrigin).population) << to_string(strategy);
    EXPECT_EQ(ra.population, a.minimise(rastrigin).population) << to_string(strategy);
    populations.push_back(ra.population);
  }
  // The same seed, but each strategy makes its own trials.
  EXPECT_NE(populations[0], populations[1]);
  EXPECT_NE(populations[0], populations[2]);
  EXPECT_NE(populations[1], populations[2]);
  // SHADE's archive starts empty on every run: the same object searches the same way again.
  DeOptions archived;
  archived.strategy = DeStrategy::Shade;
  archived.archive = true;
  archived.max_generations = 30;
  archived.seed = 9;
  auto c = make(6, -5.0, 5.0, archived);
  const DeResult rc = c.minimise(rastrigin);
  EXPECT_EQ(rc.population, c.minimise(rastrigin).population);
  EXPECT_EQ(rc.population, make(6, -5.0, 5.0, archived).minimise(rastrigin).population);
}

TEST(DifferentialEvolution, NoStrategyEverLosesItsBestInitialMember) {
  // Greedy selection: the best can only improve on the best member handed in.
  const std::vector<std::vector<double>> seeds{{0.3, -0.2, 0.1, 0.4, -0.1}};
  for (DeStrategy strategy : all_strategies) {
    DeOptions o;
    o.strategy = strategy;
    o.max_generations = 40;
    auto de = make(5, -5.12, 5.12, o);
    const DeResult r = de.minimise(rastrigin, seeds);
    EXPECT_LE(r.best_cost, rastrigin(seeds[0])) << to_string(strategy);
    EXPECT_NEAR(rastrigin(r.best), r.best_cost, 1e-12);
  }
}

// The population's spread: the root mean square distance of its members to their centroid.
double spread(const DeResult& r, std::size_t dim) {
  const std::size_t n = r.population.size() / dim;
  std::vector<double> centre(dim, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < dim; ++j) centre[j] += r.population[i * dim + j] / double(n);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < dim; ++j) sum += std::pow(r.population[i * dim + j] - centre[j], 2);
  }
  return std::sqrt(sum / double(n));
}

TEST(DifferentialEvolution, ShadesArchiveKeepsThePopulationSpreadOut) {
  // Replaced parents are still drawn into difference vectors, so the population closes
  // up more slowly on a sphere; drawing from the population alone (an archive that stays
  // empty) closes it up as without the option. Spread after the same number of
  // generations, over five seeds each way.
  const auto spread_after = [](bool archive) {
    double total = 0.0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      DeOptions o;
      o.strategy = DeStrategy::Shade;
      o.archive = archive;
      o.max_generations = 60;
      o.tolerance = 0.0;
      o.seed = seed;
      total += spread(make(10, -5.0, 5.0, o).minimise(sphere), 10);
    }
    return total;
  };
  EXPECT_GT(spread_after(true), 1.5 * spread_after(false));
}

/// What the first generation's trials do from SHADE's starting history: the share of
/// components they take from the mutant, and the mean distance a changed component moves.
/// The cost rises with every call, so no trial replaces its parent and the parents of
/// that generation are the members given.
struct FirstTrials {
  double changed_share = 0.0;
  double mean_step = 0.0;
};

FirstTrials first_trials(double memory_f, double memory_cr) {
  DeOptions o;
  o.strategy = DeStrategy::Shade;
  o.shade_memory_f = memory_f;
  o.shade_memory_cr = memory_cr;
  o.max_generations = 1;
  o.population = 20;
  const std::size_t dim = 10;
  std::vector<std::vector<double>> members;
  DeRandom rng(3);
  for (std::size_t i = 0; i < o.population; ++i) {
    std::vector<double> x(dim);
    for (double& v : x) v = rng.uniform(-5.0, 5.0);
    members.push_back(x);
  }
  std::size_t calls = 0, changed = 0, trials = 0;
  double moved = 0.0;
  const auto rising = [&](std::span<const double> x) {
    if (calls >= o.population) {
      const std::vector<double>& parent = members[calls - o.population];
      for (std::size_t j = 0; j < dim; ++j) {
        if (x[j] == parent[j]) continue;
        ++changed;
        moved += std::abs(x[j] - parent[j]);
      }
      ++trials;
    }
    return double(++calls);
  };
  make(dim, -5.0, 5.0, o).minimise(rising, members);
  EXPECT_EQ(trials, o.population);
  return {double(changed) / double(trials * dim), changed > 0 ? moved / double(changed) : 0.0};
}

TEST(DifferentialEvolution, ShadesStartingHistoryIsWhatTheFirstTrialsUse) {
  // CR 1: the mutant's component almost everywhere (the normal draw, sd 0.1, clamps to 1
  // half the time); CR 0: the forced index and the draws a little above 0.
  EXPECT_GT(first_trials(0.5, 1.0).changed_share, 0.8);
  EXPECT_LT(first_trials(0.5, 0.0).changed_share, 0.25);
  // F scales the mutant's step: F near 1 against F near 0.05 (Cauchy, scale 0.1, clamped
  // to [0.05, 1]; its tail and the bounce-back at the box keep the ratio near 3.5, and a
  // history that ignored the option would give 1).
  EXPECT_GT(first_trials(1.0, 0.9).mean_step, 2.0 * first_trials(0.05, 0.9).mean_step);
}

TEST(DifferentialEvolution, RejectsBadShadeMemory) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double cr : {1.5, -0.1, nan}) {
    DeOptions o;
    o.shade_memory_cr = cr;
    EXPECT_THROW(DifferentialEvolution({0.0}, {1.0}, o), std::invalid_argument) << cr;
  }
  for (double f : {0.0, 1.5, nan}) {
    DeOptions o;
    o.shade_memory_f = f;
    EXPECT_THROW(DifferentialEvolution({0.0}, {1.0}, o), std::invalid_argument) << f;
  }
  DeOptions edges;
  edges.shade_memory_f = 1.0;
  edges.shade_memory_cr = 0.0;
  EXPECT_NO_THROW(DifferentialEvolution({0.0}, {1.0}, edges));
}

TEST(DifferentialEvolution, StrategyNames) {
  EXPECT_EQ(to_string(DeStrategy::RandOneBin), "rand1bin");
  EXPECT_EQ(to_string(DeStrategy::JDE), "jde");
  EXPECT_EQ(to_string(DeStrategy::Shade), "shade");
}

TEST(DeRandom, NormalAndCauchyHaveTheirCentres) {
  DeRandom r(3);
  std::vector<double> n, c;
  for (int k = 0; k < 20001; ++k) {
    n.push_back(r.normal(2.0, 0.5));
    c.push_back(r.cauchy(-1.0, 0.1));
  }
  double mean = 0.0, var = 0.0;
  for (double v : n) mean += v;
  mean /= double(n.size());
  for (double v : n) var += (v - mean) * (v - mean);
  EXPECT_NEAR(mean, 2.0, 0.02);
  EXPECT_NEAR(std::sqrt(var / double(n.size())), 0.5, 0.02);
  // A Cauchy has no mean: its median is the location, its quartiles location -/+ scale.
  std::sort(c.begin(), c.end());
  EXPECT_NEAR(c[10000], -1.0, 0.01);
  EXPECT_NEAR(c[5000], -1.1, 0.01);
  EXPECT_NEAR(c[15000], -0.9, 0.01);
}

TEST(DeRandom, MappingIsSpelledOut) {
  DeRandom r(12345);
  std::mt19937_64 e(12345);
  for (int k = 0; k < 100; ++k) { EXPECT_EQ(r.uniform(), double(e() >> 11) * 0x1.0p-53); }
  DeRandom q(7);
  for (int k = 0; k < 1000; ++k) {
    const double u = q.uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_LT(q.below(3), 3u);
  }
}

}  // namespace
}  // namespace uavplan
