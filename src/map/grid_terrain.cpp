#include "uavplan/map/grid_terrain.hpp"

#include <algorithm>
#include <limits>

namespace uavplan {

namespace {

std::shared_ptr<const HeightGrid> summarised(HeightGrid grid) {
  grid.rebuild_summary();
  return std::make_shared<HeightGrid>(std::move(grid));  // non-const: see the members
}

bool same_nodes(const HeightGrid& a, const HeightGrid& b) noexcept {
  return a.spacing_m() == b.spacing_m() && a.columns() == b.columns() && a.rows() == b.rows() &&
         a.bounds().x_min_m == b.bounds().x_min_m && a.bounds().y_min_m == b.bounds().y_min_m;
}

}  // namespace

GridTerrain::GridTerrain(HeightGrid grid, HeightGrid low_grid, std::optional<HeightGrid> high_grid,
                         std::string description)
    : grid_(summarised(std::move(grid))),
      low_grid_(summarised(std::move(low_grid))),
      high_grid_(high_grid ? summarised(std::move(*high_grid)) : grid_),
      description_(std::move(description)) {}

GridTerrain::GridTerrain(HeightGrid grid, std::shared_ptr<const TileFiller> low_filler,
                         std::optional<HeightGrid> high_grid, std::string description)
    : grid_(summarised(std::move(grid))),
      high_grid_(high_grid ? summarised(std::move(*high_grid)) : grid_),
      lazy_low_(std::make_unique<LazyDilatedGrid>()),
      description_(std::move(description)) {
  lazy_low_->reset(std::move(low_filler), *grid_);
}

GridTerrain::GridTerrain(HeightGrid grid, std::string description)
    : grid_(summarised(std::move(grid))), low_grid_(grid_), high_grid_(grid_), description_(std::move(description)) {}

void GridTerrain::sample_low_nodes(HeightGrid& grid) const {
  const HeightGrid& low = low_grid();
  if (same_nodes(grid, low)) {
    for (std::size_t j = 0; j < grid.rows(); ++j)
      for (std::size_t i = 0; i < grid.columns(); ++i) grid.at(i, j) = low.at(i, j);
    return;
  }
  // A point of one of the node's cells lies within a cell of the node on each axis, and
  // the low grid's bilinear value there is a blend of its cell's corners, within one
  // low-grid cell of the point: the node's box grown by both holds them all.
  const double reach_m = grid.spacing_m() + low.spacing_m();
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    for (std::size_t i = 0; i < grid.columns(); ++i) {
      const double x = grid.node_x_m(i), y = grid.node_y_m(j);
      grid.at(i, j) = low.min_node_in(MapBounds{x - reach_m, x + reach_m, y - reach_m, y + reach_m});
    }
  }
}

}  // namespace uavplan
