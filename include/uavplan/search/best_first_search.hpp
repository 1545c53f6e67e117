#pragma once
// The one A* core. A problem type supplies states, keys for duplicate detection,
// successors and a heuristic; the search knows nothing else, so the sparse (heading fan)
// and grid (26-connected terrain or voxel) planners share it.
#include <algorithm>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "uavplan/core/deadline.hpp"
#include "uavplan/core/stop_token.hpp"
#include "uavplan/core/test_hooks.hpp"
#include "uavplan/search/flat_node_index.hpp"

namespace uavplan {

struct SearchLimits {
  /// Expansions (and refusals) between two reads of the clock and the stop flag. 16: a
  /// mountain expansion of the local replanner's lattice costs about 9 us, so every 256
  /// let a 0.2 ms budget run 2.4 ms; a clock read (tens of ns) every 16 costs nothing seen.
  static constexpr std::size_t clock_poll_interval = 16;
  std::size_t max_expansions = std::numeric_limits<std::size_t>::max();
  double max_seconds = std::numeric_limits<double>::infinity();
  /// Polled with the clock (first expansion, then every clock_poll_interval); a request
  /// ends the run as TimeBudget.
  StopToken stop{};
};

enum class SearchStatus {
  Found,       ///< a goal state was expanded: optimal on the problem's graph when the
               ///< heuristic is admissible and no state was refused
  Exhausted,   ///< the open list ran empty: no path exists under the problem's rules
  NodeBudget,  ///< max_expansions reached first
  TimeBudget,  ///< max_seconds reached first
};

struct SearchStats {
  std::size_t expanded = 0;
  std::size_t generated = 0;
  std::size_t open_peak = 0;
  std::size_t refused = 0;  ///< states accept() turned down (lazy problems only)
  double seconds = 0.0;
};

template <class State>
struct SearchResult {
  SearchStatus status = SearchStatus::Exhausted;
  std::vector<State> path;  ///< start .. goal when Found
  /// When not Found: start .. the expanded state the heuristic put nearest the goal (the
  /// best partial path, for a caller that tries to finish it another way).
  std::vector<State> closest_path;
  double cost = 0.0;
  SearchStats stats;
};

/// What a problem must offer. expand() calls emit(child_state, edge_cost) per successor.
/// A problem may instead offer expand(state, emit, is_closed): is_closed(child) tells it
/// that a successor is already closed, so it need not compute that edge at all.
/// Or expand_knowing(state, emit, known_g) (sparse keys): known_g(key) is the g the search
/// holds for a key, NaN if none (no comparison holds) and -inf once closed, so a problem
/// whose edges are dear can skip a successor the search would drop (g >= known_g) without
/// keeping a table of its own.
/// A problem may also offer accept(state) -> bool (lazy evaluation): it is asked when a
/// state leaves the open list, before the goal test and the expansion; a state it refuses
/// is dropped and its key is free again, so a later successor may take it. A problem that
/// emits successors before checking them pays only for the states the search reaches.
template <class P>
concept SearchProblem = requires(const P& p, const typename P::State& s) {
  typename P::State;
  typename P::Key;
  typename P::KeyHash;
  { p.key(s) } -> std::convertible_to<typename P::Key>;
  { p.heuristic(s) } -> std::convertible_to<double>;
  { p.is_goal(s) } -> std::convertible_to<bool>;
};

/// Optional: a problem whose keys are dense integers in [0, index_count()) (a lattice,
/// say) gets a flat array for duplicate detection instead of a hash map. Only the slots a
/// run touches are reset, so a large index range costs memory, not time per run.
template <class P>
concept DenseIndexedProblem = SearchProblem<P> && requires(const P& p, const typename P::State& s) {
  { p.index(s) } -> std::convertible_to<std::size_t>;
  { p.index_count() } -> std::convertible_to<std::size_t>;
};

/// Best-first (A*) search with a reusable workspace: node storage and the open list keep
/// their capacity between runs, so repeated planning does not allocate once warm.
template <SearchProblem Problem>
class BestFirstSearch {
 public:
  using State = typename Problem::State;
  using Key = typename Problem::Key;

  SearchResult<State> run(const Problem& problem, const State& start, const SearchLimits& limits) {
    const auto t0 = std::chrono::steady_clock::now();
    reset();
    prepare(problem);
    SearchResult<State> result;
    auto& stats = result.stats;

    push_node(problem, start, 0.0, no_parent);
    stats.generated = 1;
    std::uint32_t closest = 0;
    double closest_h = std::numeric_limits<double>::infinity();
    while (!open_.empty()) {
      const OpenEntry top = open_.top();
      open_.pop();
      Node& node = nodes_[top.node];
      // Stale: a better g for the node was pushed since, or the node was refused (g = inf).
      if (node.closed || top.g != node.g) continue;
      if constexpr (requires { problem.accept(node.state); }) {
        if (!problem.accept(node.state)) {
          node.g = std::numeric_limits<double>::infinity();
          // Refusals cost checks but are no expansions: the clock is polled on them too.
          if (++stats.refused % SearchLimits::clock_poll_interval == 0 &&
              (elapsed_s(t0) > limits.max_seconds || limits.stop.stop_requested())) {
            result.status = SearchStatus::TimeBudget;
            break;
          }
          continue;
        }
      }
      if (problem.is_goal(node.state)) {
        result.status = SearchStatus::Found;
        result.cost = node.g;
        extract_path(top.node, result.path);
        break;
      }
      node.closed = true;
      if (stats.expanded >= limits.max_expansions) {
        result.status = SearchStatus::NodeBudget;
        break;
      }
      ++stats.expanded;
      if (const double h = top.f - top.g; h < closest_h) closest_h = h, closest = top.node;
      // At the first expansion (a stop already requested, or no time at all, ends the run
      // before any work) and every clock_poll_interval-th after.
      if (stats.expanded % SearchLimits::clock_poll_interval == 1) {
        if (stats.expanded > 1) test_hooks::under_way(test_hooks::Phase::Search, limits.stop);
        if (elapsed_s(t0) > limits.max_seconds || limits.stop.stop_requested()) {
          result.status = SearchStatus::TimeBudget;
          break;
        }
      }
      const std::uint32_t parent = top.node;
      const State parent_state = node.state;  // nodes_ may reallocate while expanding
      const double parent_g = node.g;
      const auto emit = [&](const State& child, double edge_cost) {
        ++stats.generated;
        relax(problem, child, parent_g + edge_cost, parent);
      };
      if constexpr (requires { problem.expand_knowing(parent_state, emit, known_g_probe{}); }) {
        // Problems with costly edges can skip successors the search would drop: into a
        // closed key, or no better than the g it holds for the key.
        problem.expand_knowing(parent_state, emit, [&](const Key& key) { return known_g(key); });
      } else if constexpr (requires { problem.expand(parent_state, emit, closed_probe{}); }) {
        // Problems with costly edges can skip successors that are already closed.
        problem.expand(parent_state, emit, [&](const State& child) { return is_closed(problem, child); });
      } else {
        problem.expand(parent_state, emit);
      }
      stats.open_peak = std::max(stats.open_peak, open_.size());
    }
    if (result.status != SearchStatus::Found && !nodes_.empty()) extract_path(closest, result.closest_path);
    stats.seconds = elapsed_s(t0);
    return result;
  }

 private:
  static constexpr std::uint32_t no_parent = std::numeric_limits<std::uint32_t>::max();
  static_assert(FlatNodeIndex<Key, typename Problem::KeyHash>::none == no_parent);

  struct Node {
    State state;
    double g;
    std::uint32_t parent;
    bool closed;
  };
  struct OpenEntry {
    double f;
    double g;
    std::uint32_t node;
    // Lowest f first; among equal f, deepest (largest g) first.
    bool operator<(const OpenEntry& o) const noexcept { return f != o.f ? f > o.f : g < o.g; }
  };
  struct OpenQueue : std::priority_queue<OpenEntry> {
    void clear() noexcept { this->c.clear(); }
    void reserve(std::size_t n) { this->c.reserve(n); }
  };

  static constexpr bool dense = DenseIndexedProblem<Problem>;

  /// Stands in for the closed-test callable when detecting the three-argument expand.
  struct closed_probe {
    bool operator()(const State&) const noexcept { return false; }
  };
  /// Stands in for the known-g callable when detecting expand_knowing.
  struct known_g_probe {
    double operator()(const Key&) const noexcept { return 0.0; }
  };

  /// The g held for a key: NaN if no node has it (every comparison with it is false, so a
  /// problem skips nothing it has no node for, whatever its costs), -inf once closed
  /// (sparse keys only).
  double known_g(const Key& key) const noexcept {
    static_assert(!dense, "expand_knowing is for problems with sparse keys");
    const std::uint32_t id = index_.find(key);
    if (id == no_parent) return std::numeric_limits<double>::quiet_NaN();
    const Node& n = nodes_[id];
    return n.closed ? -std::numeric_limits<double>::infinity() : n.g;
  }

  bool is_closed(const Problem& problem, const State& s) const {
    const std::uint32_t id = find_node(problem, s);
    return id != no_parent && nodes_[id].closed;
  }

  void reset() {
    nodes_.clear();
    index_.clear();
    open_.clear();
    // Slots are recorded when first used, so a run that stopped early (or threw) still
    // leaves nothing stale behind for the next one.
    for (const std::size_t slot : dense_touched_) dense_index_[slot] = no_parent;
    dense_touched_.clear();
  }

  void prepare(const Problem& problem) {
    if constexpr (dense) {
      const std::size_t count = problem.index_count();
      if (dense_index_.size() < count) dense_index_.resize(count, no_parent);
    }
  }

  void push_node(const Problem& problem, const State& s, double g, std::uint32_t parent) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{s, g, parent, false});
    if constexpr (dense) {
      const std::size_t slot = problem.index(s);
      dense_index_[slot] = id;
      dense_touched_.push_back(slot);
    } else {
      index_.insert(problem.key(s), id);
    }
    open_.push(OpenEntry{g + problem.heuristic(s), g, id});
  }

  std::uint32_t find_node(const Problem& problem, const State& s) const {
    if constexpr (dense) {
      return dense_index_[problem.index(s)];
    } else {
      return index_.find(problem.key(s));
    }
  }

  void relax(const Problem& problem, const State& child, double g, std::uint32_t parent) {
    const std::uint32_t id = find_node(problem, child);
    if (id == no_parent) {
      push_node(problem, child, g, parent);
      return;
    }
    Node& existing = nodes_[id];
    if (existing.closed || g >= existing.g) return;
    existing.state = child;
    existing.g = g;
    existing.parent = parent;
    open_.push(OpenEntry{g + problem.heuristic(child), g, id});
  }

  void extract_path(std::uint32_t id, std::vector<State>& path) const {
    for (; id != no_parent; id = nodes_[id].parent) path.push_back(nodes_[id].state);
    std::reverse(path.begin(), path.end());
  }

  static double elapsed_s(std::chrono::steady_clock::time_point t0) { return seconds_since(t0); }

  std::vector<Node> nodes_;
  FlatNodeIndex<Key, typename Problem::KeyHash> index_;  // sparse keys: key -> node id
  OpenQueue open_;
  std::vector<std::uint32_t> dense_index_;  // dense mode: node id per slot, or no_parent
  std::vector<std::size_t> dense_touched_;
};

}  // namespace uavplan
