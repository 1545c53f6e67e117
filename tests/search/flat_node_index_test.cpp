// The search core's sparse-key index (FlatNodeIndex) and the g it tells a problem
// (expand_knowing), each against an independent reference.
#include "uavplan/search/flat_node_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <unordered_map>
#include <vector>

#include "uavplan/search/best_first_search.hpp"

namespace uavplan {
namespace {

struct Mixed {
  std::size_t operator()(std::uint64_t k) const noexcept { return std::size_t(k * 0x9e3779b97f4a7c15ULL >> 7); }
};
struct Colliding {  // every key in one slot: only the probing finds them
  std::size_t operator()(std::uint64_t) const noexcept { return 5; }
};

template <class Hash>
void expect_matches_a_map(std::size_t keys, std::uint64_t seed) {
  FlatNodeIndex<std::uint64_t, Hash> index;
  std::unordered_map<std::uint64_t, std::uint32_t> reference;
  std::mt19937_64 rng(seed);
  // Extremes included: no key value may stand for "empty".
  std::vector<std::uint64_t> inserted{0, ~std::uint64_t{0}, ~std::uint64_t{0} - 1};
  while (inserted.size() < keys) inserted.push_back(rng() >> (rng() % 40));
  for (int round = 0; round < 2; ++round) {  // the second after clear(): a warm index
    reference.clear();
    for (const std::uint64_t k : inserted) {
      if (reference.count(k)) continue;
      const auto id = static_cast<std::uint32_t>(reference.size());
      ASSERT_EQ(index.find(k), index.none);
      index.insert(k, id);
      reference.emplace(k, id);
    }
    for (const auto& [k, id] : reference) ASSERT_EQ(index.find(k), id) << k;
    std::size_t absent = 0;
    for (int q = 0; q < 2000; ++q) {
      const std::uint64_t k = rng();
      if (reference.count(k)) continue;
      ASSERT_EQ(index.find(k), index.none) << k;
      ++absent;
    }
    EXPECT_GT(absent, 1900u);
    index.clear();
    for (const auto& [k, id] : reference) ASSERT_EQ(index.find(k), index.none) << k;
  }
}

TEST(FlatNodeIndex, FindsWhatAMapFindsThroughGrowthAndClear) {
  expect_matches_a_map<Mixed>(40000, 1);  // from 4,096 slots, four doublings
}

TEST(FlatNodeIndex, FindsEveryKeyWhenAllShareOneSlot) { expect_matches_a_map<Colliding>(600, 2); }

/// Shortest paths on a grid with sparse (packed) keys, edges dearer to the east. With
/// `knowing` it offers expand_knowing and checks what the search tells it against its own
/// record of what it emitted.
struct GridProblem {
  struct State {
    int x, y;
    double g;
  };
  using Key = std::uint64_t;
  using KeyHash = Mixed;
  int size = 40;
  bool knowing = false;
  mutable std::unordered_map<Key, double> emitted;  // best g emitted per key (own record)
  mutable std::unordered_map<Key, bool> expanded;
  mutable std::unordered_map<Key, bool> refused_once;
  mutable int probes = 0, mismatches = 0, skipped = 0, refused = 0;

  Key key(const State& s) const noexcept { return (std::uint64_t(s.x) << 32) | std::uint64_t(s.y); }
  double heuristic(const State& s) const noexcept { return std::hypot(size - 1 - s.x, size - 1 - s.y); }
  bool is_goal(const State& s) const noexcept { return s.x == size - 1 && s.y == size - 1; }
  /// Lazy refusals: a state in every eleventh cell is turned down the first time it is
  /// taken; the search then holds g = +inf for its key until a later successor takes it.
  bool accept(const State& s) const {
    if ((3 * s.x + s.y) % 11 != 0 || (s.x == 0 && s.y == 0) || is_goal(s) || refused_once[key(s)]) return true;
    refused_once[key(s)] = true;
    emitted[key(s)] = std::numeric_limits<double>::infinity();
    ++refused;
    return false;
  }

  template <class Emit>
  void children(const State& s, Emit& emit, const std::function<bool(const State&, double)>& keep) const {
    expanded[key(s)] = true;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const int x = s.x + dx, y = s.y + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= size || y >= size) continue;
        if (x == size / 2 && y > 2) continue;  // a wall with a gap
        const double edge = std::hypot(dx, dy) * (1.0 + 0.02 * x);
        const State child{x, y, s.g + edge};
        if (!keep(child, child.g)) continue;
        double& best = emitted.try_emplace(key(child), std::numeric_limits<double>::infinity()).first->second;
        if (child.g < best && !expanded.count(key(child))) best = child.g;
        emit(child, edge);
      }
    }
  }
  template <class Emit>
  void expand(const State& s, Emit&& emit) const {
    children(s, emit, [](const State&, double) { return true; });
  }
  template <class Emit, class KnownG>
  void expand_knowing(const State& s, Emit&& emit, KnownG&& known_g) const {
    if (!knowing) return expand(s, emit);
    ++probes;
    mismatches += known_g(key(s)) != -std::numeric_limits<double>::infinity();  // closed: itself
    mismatches += !std::isnan(known_g(Key{1} << 60));                           // never seen: no comparison holds
    children(s, emit, [&](const State& c, double g) {
      const double known = known_g(key(c));
      const auto it = emitted.find(key(c));
      const double mine = expanded.count(key(c)) ? -std::numeric_limits<double>::infinity()
                          : it == emitted.end()  ? std::numeric_limits<double>::quiet_NaN()
                                                 : it->second;
      mismatches += !(known == mine || (std::isnan(known) && std::isnan(mine)));
      if (g >= known) {
        ++skipped;
        return false;
      }
      return true;
    });
  }
};

TEST(FlatNodeIndex, TheSearchTellsAProblemTheGItHoldsAndTheAnswerStands) {
  BestFirstSearch<GridProblem> search;
  GridProblem plain;
  const SearchResult<GridProblem::State> a = search.run(plain, {0, 0, 0.0}, SearchLimits{});
  GridProblem knowing;
  knowing.knowing = true;
  const SearchResult<GridProblem::State> b = search.run(knowing, {0, 0, 0.0}, SearchLimits{});
  ASSERT_EQ(a.status, SearchStatus::Found);
  ASSERT_EQ(b.status, SearchStatus::Found);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.path.size(), b.path.size());
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
  EXPECT_GT(knowing.probes, 100);
  EXPECT_EQ(knowing.mismatches, 0);
  EXPECT_GT(knowing.skipped, 100);  // the skip was exercised
  EXPECT_GT(knowing.refused, 10);   // and so were refused keys (g = +inf)
  EXPECT_EQ(knowing.refused, plain.refused);
  EXPECT_LT(b.stats.generated, a.stats.generated);
}

}  // namespace
}  // namespace uavplan
