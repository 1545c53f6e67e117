#include "uavplan/local/threat_probability_grid.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

ThreatProbabilityGrid::ThreatProbabilityGrid(const MapQuery& map, double x0, double x1, double y0, double y1,
                                             double spacing_m)
    : map_(map), x0_(x0), y0_(y0), spacing_(spacing_m) {
  if (!(spacing_m > 0.0) || !(x1 > x0) || !(y1 > y0)) return;  // empty: every query goes to the map
  nx_ = std::size_t(std::ceil((x1 - x0) / spacing_m)) + 1;
  ny_ = std::size_t(std::ceil((y1 - y0) / spacing_m)) + 1;
  nodes_.assign(nx_ * ny_, -1.0);
}

double ThreatProbabilityGrid::node(std::size_t i, std::size_t j) {
  double& v = nodes_[j * nx_ + i];
  if (v < 0.0) v = map_.threat_probability(Vec3(x0_ + double(i) * spacing_, y0_ + double(j) * spacing_, 0.0));
  return v;
}

double ThreatProbabilityGrid::operator()(const Vec3& p) {
  const double u = (p.x() - x0_) / spacing_;
  const double v = (p.y() - y0_) / spacing_;
  if (nx_ < 2 || ny_ < 2 || !(u >= 0.0 && v >= 0.0 && u < double(nx_ - 1) && v < double(ny_ - 1))) {
    return map_.threat_probability(p);
  }
  const auto i = std::size_t(u);
  const auto j = std::size_t(v);
  const double fu = u - double(i);
  const double fv = v - double(j);
  const double bottom = (1.0 - fu) * node(i, j) + fu * node(i + 1, j);
  const double top = (1.0 - fu) * node(i, j + 1) + fu * node(i + 1, j + 1);
  return (1.0 - fv) * bottom + fv * top;
}

}  // namespace uavplan
