#include "uavplan/map/height_grid.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

double HeightGrid::node_count(const MapBounds& b, double spacing_m) noexcept {
  return (std::floor(b.width_m() / spacing_m) + 2.0) * (std::floor(b.depth_m() / spacing_m) + 2.0);
}

HeightGrid::HeightGrid(const MapBounds& bounds, double spacing_m, double fill_m)
    : bounds_(bounds), spacing_m_(spacing_m) {
  // One node past the far edge when the extent is not a whole number of cells, so that
  // every point inside the bounds lies between nodes.
  columns_ = static_cast<std::size_t>(std::ceil(bounds.width_m() / spacing_m - 1e-9)) + 1;
  rows_ = static_cast<std::size_t>(std::ceil(bounds.depth_m() / spacing_m - 1e-9)) + 1;
  values_.assign(columns_ * rows_, fill_m);
}

double HeightGrid::bilinear(double x_m, double y_m) const noexcept {
  const double u = std::clamp((x_m - bounds_.x_min_m) / spacing_m_, 0.0, double(columns_ - 1));
  const double v = std::clamp((y_m - bounds_.y_min_m) / spacing_m_, 0.0, double(rows_ - 1));
  const auto i = std::min(static_cast<std::size_t>(u), columns_ >= 2 ? columns_ - 2 : 0);
  const auto j = std::min(static_cast<std::size_t>(v), rows_ >= 2 ? rows_ - 2 : 0);
  const std::size_t i1 = std::min(i + 1, columns_ - 1);
  const std::size_t j1 = std::min(j + 1, rows_ - 1);
  const double fu = u - double(i);
  const double fv = v - double(j);
  const double h00 = at(i, j), h10 = at(i1, j), h01 = at(i, j1), h11 = at(i1, j1);
  return (h00 * (1 - fu) + h10 * fu) * (1 - fv) + (h01 * (1 - fu) + h11 * fu) * fv;
}

void HeightGrid::node_range(const MapBounds& box, std::size_t& i0, std::size_t& i1,
                            std::size_t& j0, std::size_t& j1) const noexcept {
  auto to_index = [this](double offset, std::size_t count, bool up) {
    const double cell = offset / spacing_m_;
    const double r = up ? std::ceil(cell) : std::floor(cell);
    return static_cast<std::size_t>(std::clamp(r, 0.0, double(count - 1)));
  };
  i0 = to_index(box.x_min_m - bounds_.x_min_m, columns_, false);
  i1 = to_index(box.x_max_m - bounds_.x_min_m, columns_, true);
  j0 = to_index(box.y_min_m - bounds_.y_min_m, rows_, false);
  j1 = to_index(box.y_max_m - bounds_.y_min_m, rows_, true);
}

}  // namespace uavplan
