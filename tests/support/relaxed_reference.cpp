#include "relaxed_reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace uavplan::test {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

struct Move {
  int di, dj, dk;
};

/// Where the nodes are: start + (i, j, k) * (h, h, v), re-indexed from 0 inside the band.
struct Grid {
  double x0 = 0, y0 = 0, z0 = 0, h = 1, v = 1;
  int nx = 0, ny = 0, nz = 0;
  std::size_t start = 0;  ///< the node at the start (exactly: position() returns it)
  Vec3 start_position = Vec3::Zero();

  std::size_t count() const { return std::size_t(nx) * std::size_t(ny) * std::size_t(nz); }
  std::size_t index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(ny) + std::size_t(j)) * std::size_t(nx) + std::size_t(i);
  }
  Vec3 position(std::size_t n) const {
    if (n == start) return start_position;
    const auto i = int(n % std::size_t(nx)), j = int(n / std::size_t(nx) % std::size_t(ny)),
               k = int(n / (std::size_t(nx) * std::size_t(ny)));
    return {x0 + h * i, y0 + h * j, z0 + v * k};
  }
};

/// Spans of lattice indices covering [lo, hi] with the anchor a on a node: first index,
/// count, and the index of the anchor.
struct Axis {
  double origin;
  int count;
  int anchor;
};
Axis axis(double lo, double hi, double anchor, double step) {
  const int below = int(std::floor((anchor - lo) / step + 1e-9));
  const int above = int(std::floor((hi - anchor) / step + 1e-9));
  const int b = std::max(below, 0), a = std::max(above, 0);
  return {anchor - b * step, a + b + 1, b};
}

Grid make_grid(const PlanningProblem& p, const RelaxedLattice& lattice) {
  const MapBounds& b = p.map.bounds();
  Grid g;
  g.h = lattice.horizontal_cell_m;
  g.v = std::min(lattice.max_vertical_cell_m, g.h * std::tan(p.vehicle.max_climb_rad) * (1.0 - 1e-6));
  const Axis ax = axis(b.x_min_m, b.x_max_m, p.start.x(), g.h);
  const Axis ay = axis(b.y_min_m, b.y_max_m, p.start.y(), g.h);
  const Axis az = axis(std::min(lattice.min_altitude_m, p.start.z()), std::max(lattice.max_altitude_m, p.start.z()),
                       p.start.z(), g.v);
  g.x0 = ax.origin, g.y0 = ay.origin, g.z0 = az.origin;
  g.nx = ax.count, g.ny = ay.count, g.nz = az.count;
  g.start = g.index(ax.anchor, ay.anchor, az.anchor);
  g.start_position = p.start;
  return g;
}

/// The 16 horizontal directions, each with every level step its climb allows (at most 2).
std::vector<Move> make_moves(const Grid& g, double max_climb_rad) {
  static constexpr int planar[16][2] = {{1, 0}, {1, 1}, {0, 1},  {-1, 1}, {-1, 0},  {-1, -1}, {0, -1}, {1, -1},
                                        {2, 1}, {1, 2}, {-1, 2}, {-2, 1}, {-2, -1}, {-1, -2}, {1, -2}, {2, -1}};
  std::vector<Move> moves;
  for (const auto& d : planar) {
    const double run = g.h * std::hypot(d[0], d[1]);
    const int levels = std::min(2, int(std::floor(run * std::tan(max_climb_rad) / g.v + 1e-9)));
    for (int dk = -levels; dk <= levels; ++dk) moves.push_back({d[0], d[1], dk});
  }
  return moves;
}

/// A leg of the relaxation: safe and within the climb limit (the validator's own checks).
bool leg_ok(const PlanningProblem& p, const Vec3& a, const Vec3& b) {
  return p.validator.climb_ok(a, b) && p.validator.segment_ok(a, b);
}

class LatticeSearch {
 public:
  LatticeSearch(const PlanningProblem& p, const RelaxedLattice& lattice)
      : p_(p),
        lattice_(lattice),
        grid_(make_grid(p, lattice)),
        moves_(make_moves(grid_, p.vehicle.max_climb_rad)),
        goal_(grid_.count()),
        g_(goal_ + 1, infinity),
        parent_(goal_ + 1, npos),
        closed_(goal_ + 1, 0),
        node_state_(goal_, 0) {}

  RelaxedReference run() {
    RelaxedReference out;
    out.nodes = grid_.count();
    const std::size_t start = grid_.start;
    g_[start] = 0.0;
    open_.push({heuristic(grid_.position(start)), 0.0, start, npos});
    while (!open_.empty() && out.expansions < lattice_.max_expansions) {
      const Entry e = open_.top();
      open_.pop();
      if (closed_[e.node]) continue;
      if (e.parent != npos) {
        verify(e);
        continue;
      }
      if (e.g > g_[e.node]) continue;  // superseded by a cheaper verified route
      closed_[e.node] = 1;
      if (e.node == goal_) {
        out.found = true;
        break;
      }
      ++out.expansions;
      expand(e.node);
    }
    if (!out.found) return out;
    std::vector<std::size_t> chain;
    for (std::size_t n = goal_; n != npos; n = parent_[n]) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    std::vector<double> cumulative;
    for (std::size_t n : chain) {
      out.lattice_path.push_back(point(n));
      cumulative.push_back(g_[n]);
    }
    out.lattice_cost = g_[goal_];
    shortcut(out, cumulative);
    tighten(out.path);
    out.cost = 0.0;
    for (std::size_t k = 1; k < out.path.size(); ++k) out.cost += p_.cost.segment_cost(out.path[k - 1], out.path[k]);
    return out;
  }

 private:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  /// An open-list entry. Lazy A*: a child is queued with the optimistic g of its parent
  /// plus the edge's lower bound (parent set, not yet checked); only when that entry comes
  /// first is the edge checked and costed, and the child queued again with its true g
  /// (parent npos). Every key is a lower bound of the route it stands for, so the first
  /// checked entry of a node to come out is its cheapest route: A*'s optimality holds,
  /// while edges to nodes that never come near the front are never checked.
  struct Entry {
    double f, g;
    std::size_t node, parent;
    /// Ties in f go to the deeper entry (larger g).
    bool operator>(const Entry& o) const { return f != o.f ? f > o.f : g < o.g; }
  };

  Vec3 point(std::size_t n) const { return n == goal_ ? p_.goal : grid_.position(n); }

  double heuristic(const Vec3& q) const { return p_.cost.lower_bound(q, p_.goal); }

  bool node_ok(std::size_t n) {
    if (node_state_[n] == 0) node_state_[n] = p_.validator.point_ok(grid_.position(n)) ? 1 : 2;
    return node_state_[n] == 1;
  }

  void verify(const Entry& e) {
    if (e.g >= g_[e.node]) return;  // a checked route is already no dearer than this one can be
    const Vec3 a = point(e.parent), b = point(e.node);
    if (!leg_ok(p_, a, b)) return;
    const double g = g_[e.parent] + p_.cost.segment_cost(a, b);
    if (g >= g_[e.node]) return;
    g_[e.node] = g;
    parent_[e.node] = e.parent;
    open_.push({g + heuristic(b), g, e.node, npos});
  }

  void enqueue(std::size_t u, std::size_t n, const Vec3& a, const Vec3& b) {
    const double optimistic = g_[u] + p_.cost.lower_bound(a, b);
    if (optimistic >= g_[n]) return;
    open_.push({optimistic + heuristic(b), optimistic, n, u});
  }

  void expand(std::size_t u) {
    const Vec3 a = grid_.position(u);
    const int i = int(u % std::size_t(grid_.nx)), j = int(u / std::size_t(grid_.nx) % std::size_t(grid_.ny)),
              k = int(u / (std::size_t(grid_.nx) * std::size_t(grid_.ny)));
    for (const Move& m : moves_) {
      const int ni = i + m.di, nj = j + m.dj, nk = k + m.dk;
      if (ni < 0 || nj < 0 || nk < 0 || ni >= grid_.nx || nj >= grid_.ny || nk >= grid_.nz) continue;
      const std::size_t n = grid_.index(ni, nj, nk);
      if (closed_[n] || !node_ok(n)) continue;
      enqueue(u, n, a, grid_.position(n));
    }
    if (Vec2(a.x() - p_.goal.x(), a.y() - p_.goal.y()).norm() <= lattice_.goal_radius_cells * grid_.h) {
      enqueue(u, goal_, a, p_.goal);
    }
  }

  /// Greedy string pulling: from each kept point, the farthest later point whose direct
  /// leg is feasible and no dearer than the lattice path between them.
  void shortcut(RelaxedReference& out, const std::vector<double>& cumulative) const {
    const std::vector<Vec3>& q = out.lattice_path;
    const std::size_t last = q.size() - 1;
    out.path = {q.front()};
    out.cost = 0.0;
    for (std::size_t i = 0; i < last;) {
      std::size_t next = i + 1;
      double step = cumulative[i + 1] - cumulative[i];
      for (std::size_t j = last; j > i + 1; --j) {
        if (!p_.validator.climb_ok(q[i], q[j])) continue;
        const double direct = p_.cost.segment_cost(q[i], q[j]);
        if (direct > cumulative[j] - cumulative[i] + 1e-9) continue;
        if (!p_.validator.segment_ok(q[i], q[j])) continue;
        next = j;
        step = direct;
        break;
      }
      out.path.push_back(q[next]);
      out.cost += step;
      i = next;
    }
  }

  /// Pulls the string taut off the lattice: each inner point is moved by a step towards any
  /// of the 26 neighbouring directions when its two legs stay feasible and get cheaper, the
  /// step halving from half a cell to a few centimetres; points whose neighbours can be
  /// joined directly at no extra cost are dropped. A local optimum of the relaxation near
  /// the lattice path: what is left of the lattice's error is the choice of the route.
  void tighten(std::vector<Vec3>& q) const {
    auto pair_cost = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
      return p_.cost.segment_cost(a, b) + p_.cost.segment_cost(b, c);
    };
    for (double step = 0.5 * grid_.h; step >= lattice_.tighten_step_m; step *= 0.5) {
      for (int sweep = 0; sweep < lattice_.tighten_sweeps; ++sweep) {
        bool moved = false;
        for (std::size_t i = 1; i + 1 < q.size(); ++i) {
          double here = pair_cost(q[i - 1], q[i], q[i + 1]);
          for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dz = -1; dz <= 1; ++dz) {
                if (dx == 0 && dy == 0 && dz == 0) continue;
                const Vec3 c = q[i] + step * Vec3(dx, dy, dz);
                if (p_.cost.lower_bound(q[i - 1], c) + p_.cost.lower_bound(c, q[i + 1]) >= here) continue;
                const double there = pair_cost(q[i - 1], c, q[i + 1]);
                if (there >= here - 1e-9) continue;
                if (!p_.validator.point_ok(c) || !leg_ok(p_, q[i - 1], c) || !leg_ok(p_, c, q[i + 1])) continue;
                q[i] = c;
                here = there;
                moved = true;
              }
            }
          }
        }
        drop_redundant(q);
        if (!moved) break;
      }
    }
  }

  void drop_redundant(std::vector<Vec3>& q) const {
    for (std::size_t i = 1; i + 1 < q.size();) {
      const double kept = p_.cost.segment_cost(q[i - 1], q[i]) + p_.cost.segment_cost(q[i], q[i + 1]);
      if (p_.cost.segment_cost(q[i - 1], q[i + 1]) <= kept && leg_ok(p_, q[i - 1], q[i + 1])) {
        q.erase(q.begin() + std::ptrdiff_t(i));
      } else {
        ++i;
      }
    }
  }

  const PlanningProblem& p_;
  const RelaxedLattice& lattice_;
  Grid grid_;
  std::vector<Move> moves_;
  std::size_t goal_;
  std::vector<double> g_;
  std::vector<std::size_t> parent_;
  std::vector<std::uint8_t> closed_;
  std::vector<std::uint8_t> node_state_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

}  // namespace

RelaxedReference relaxed_reference_optimum(const PlanningProblem& problem, const RelaxedLattice& lattice) {
  return LatticeSearch(problem, lattice).run();
}

}  // namespace uavplan::test
