#include "uavplan/planners/cost_to_go_grid.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "uavplan/map/clearance_floor_bounds.hpp"
#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
// sqrt(4 - 2 sqrt 2) = 1.08239..., rounded up: the longest an octile lattice path along a
// straight line can be relative to the line.
constexpr double octile_factor = 1.0824;

/// Horizontal distance from p to the box [x0, x1] x [y0, y1].
double box_distance_m(const Vec2& p, double x0, double x1, double y0, double y1) {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  return std::hypot(dx, dy);
}

/// The map bounds cut to the box around the range ellipse |p - s| + |p - g| <= l_max.
MapBounds search_region(const PlanningProblem& pb) {
  MapBounds r = pb.map.bounds();
  if (!std::isfinite(pb.max_range_m)) return r;
  const Vec2 s = horizontal(pb.start), g = horizontal(pb.goal);
  const double a = 0.5 * pb.max_range_m;
  const double f = 0.5 * (g - s).norm();
  const double b = std::sqrt(std::max(a * a - f * f, 0.0));
  const double theta = std::atan2(g.y() - s.y(), g.x() - s.x());
  const double c = std::cos(theta), sn = std::sin(theta);
  const double hx = std::sqrt(a * a * c * c + b * b * sn * sn);
  const double hy = std::sqrt(a * a * sn * sn + b * b * c * c);
  const Vec2 m = 0.5 * (s + g);
  r.x_min_m = std::max(r.x_min_m, m.x() - hx);
  r.x_max_m = std::min(r.x_max_m, m.x() + hx);
  r.y_min_m = std::max(r.y_min_m, m.y() - hy);
  r.y_max_m = std::min(r.y_max_m, m.y() + hy);
  return r;
}

}  // namespace

bool CostToGoGrid::cell_free(std::ptrdiff_t i, std::ptrdiff_t j) const noexcept {
  if (i < 0 || j < 0 || i >= std::ptrdiff_t(columns_) || j >= std::ptrdiff_t(rows_)) return false;
  return free_[std::size_t(j) * columns_ + std::size_t(i)] != 0;
}

void CostToGoGrid::build(const PlanningProblem& pb) {
  active_ = false;
  goal_ = horizontal(pb.goal);  // lower_bound_m() falls back on the straight line to it
  const Ceiling& ceiling = pb.vehicle.ceiling;
  if (ceiling.reference != Ceiling::Reference::AboveDatum) return;
  // The floor bounds need the map's layers; another MapQuery keeps the straight line.
  const auto* map = dynamic_cast<const EquivalentDigitalMap*>(&pb.map);
  if (map == nullptr) return;
  const MapBounds region = search_region(pb);
  if (!(region.width_m() > 0.0) || !(region.depth_m() > 0.0)) return;

  const double area = region.width_m() * region.depth_m();
  cell_m_ = std::max(pb.map.resolution_m(), std::sqrt(area / (0.9 * double(max_corners))));
  columns_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(region.width_m() / cell_m_)));
  rows_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(region.depth_m() / cell_m_)));
  x0_m_ = region.x_min_m;
  y0_m_ = region.y_min_m;

  // A flyable point has z - floor >= clearance - tolerance and z <= ceiling (validator's
  // point_ok and piece_ok); a floor above the difference rules out the whole column.
  const double highest_floor_m = ceiling.value_m - pb.validator.band_allowance_m() -
                                 pb.validator.required_clearance_m() + 2.0 * length_tolerance_m + 1e-6;
  floor_bound_m_.assign(columns_ * rows_, 0.0);
  // Only whether a bound is above highest_floor_m is asked: a floor dilated where it is
  // read is then dilated only where the ground comes near the ceiling.
  clearance_floor_lower_bounds(*map, x0_m_, y0_m_, cell_m_, columns_, rows_, floor_bound_m_, highest_floor_m);
  const Vec2 s = horizontal(pb.start);
  free_.assign(columns_ * rows_, 0);
  blocked_count_ = 0;
  for (std::size_t j = 0; j < rows_; ++j) {
    for (std::size_t i = 0; i < columns_; ++i) {
      const double x0 = x0_m_ + double(i) * cell_m_, y0 = y0_m_ + double(j) * cell_m_;
      const double x1 = x0 + cell_m_, y1 = y0 + cell_m_;
      const bool out_of_range =
          box_distance_m(s, x0, x1, y0, y1) + box_distance_m(goal_, x0, x1, y0, y1) > pb.max_range_m;
      const bool blocked = floor_bound_m_[j * columns_ + i] > highest_floor_m || out_of_range;
      free_[j * columns_ + i] = blocked ? 0 : 1;
      blocked_count_ += blocked ? 1 : 0;
    }
  }
  if (blocked_count_ == 0) return;  // the straight line is as good
  const auto gi =
      static_cast<std::size_t>(std::clamp(std::floor((goal_.x() - x0_m_) / cell_m_), 0.0, double(columns_ - 1)));
  const auto gj =
      static_cast<std::size_t>(std::clamp(std::floor((goal_.y() - y0_m_) / cell_m_), 0.0, double(rows_ - 1)));
  if (!cell_free(std::ptrdiff_t(gi), std::ptrdiff_t(gj))) return;
  run_dijkstra(gi, gj);
  for (double& d : distance_m_) d /= octile_factor;
  active_ = true;
}

void CostToGoGrid::run_dijkstra(std::size_t gi, std::size_t gj) {
  const std::size_t cw = columns_ + 1;
  distance_m_.assign(cw * (rows_ + 1), inf);
  heap_.clear();
  auto later = [](const std::pair<double, std::uint32_t>& a, const std::pair<double, std::uint32_t>& b) {
    return a.first > b.first;
  };
  auto push = [&](std::size_t c, double d) {
    if (!(d < distance_m_[c])) return;
    distance_m_[c] = d;
    heap_.emplace_back(d, static_cast<std::uint32_t>(c));
    std::push_heap(heap_.begin(), heap_.end(), later);
  };
  // The goal's cell corners start at -k |g' - g|: with them the result L(c) is at most k
  // times the free-space distance from c to the goal itself (via g' within the free goal
  // cell), not to a corner of it.
  for (std::size_t dj = 0; dj <= 1; ++dj) {
    for (std::size_t di = 0; di <= 1; ++di) {
      const Vec2 g(x0_m_ + double(gi + di) * cell_m_, y0_m_ + double(gj + dj) * cell_m_);
      push(corner(gi + di, gj + dj), -octile_factor * (g - goal_).norm());
    }
  }
  const double diagonal = std::sqrt(2.0) * cell_m_;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [d, c] = heap_.back();
    heap_.pop_back();
    if (d > distance_m_[c]) continue;
    const auto i = std::ptrdiff_t(c % cw), j = std::ptrdiff_t(c / cw);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const std::ptrdiff_t ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni > std::ptrdiff_t(columns_) || nj > std::ptrdiff_t(rows_)) continue;
        bool allowed;
        if (di != 0 && dj != 0) {
          allowed = cell_free(std::min(i, ni), std::min(j, nj));  // the cell it crosses
        } else if (dj == 0) {
          allowed = cell_free(std::min(i, ni), j - 1) || cell_free(std::min(i, ni), j);
        } else {
          allowed = cell_free(i - 1, std::min(j, nj)) || cell_free(i, std::min(j, nj));
        }
        if (!allowed) continue;
        push(corner(std::size_t(ni), std::size_t(nj)), d + (di != 0 && dj != 0 ? diagonal : cell_m_));
      }
    }
  }
}

double CostToGoGrid::lower_bound_m(const Vec3& p) const noexcept {
  const Vec2 q = horizontal(p);
  const double straight = (q - goal_).norm();
  if (!active_) return straight;
  const double fx = (q.x() - x0_m_) / cell_m_, fy = (q.y() - y0_m_) / cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= double(columns_) && fy <= double(rows_))) return straight;
  const auto i = std::min(static_cast<std::size_t>(fx), columns_ - 1);
  const auto j = std::min(static_cast<std::size_t>(fy), rows_ - 1);
  // On a boundary p also lies in the neighbouring cell; a blocked cell proves nothing.
  if (!free_[j * columns_ + i]) return straight;
  // From p to any corner c of its free cell is a straight line inside the cell, so the
  // free-space distance from p is at least D(c) - |p - c| >= L(c) / k - |p - c|. Each term
  // is 1-Lipschitz in p, so their maximum is a consistent heuristic as well as admissible.
  double best = straight;
  for (std::size_t dj = 0; dj <= 1; ++dj) {
    for (std::size_t di = 0; di <= 1; ++di) {
      const double d = distance_m_[corner(i + di, j + dj)];
      // Every corner of a free cell is within reach of any point of it: an unreached
      // corner means p cannot reach the goal either.
      if (d == inf) return inf;
      const Vec2 c(x0_m_ + double(i + di) * cell_m_, y0_m_ + double(j + dj) * cell_m_);
      best = std::max(best, d - (q - c).norm());
    }
  }
  return best;
}

}  // namespace uavplan
