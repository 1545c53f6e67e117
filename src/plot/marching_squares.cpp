#include "uavplan/plot/marching_squares.hpp"

namespace uavplan::plot {

namespace {

Vec2 crossing(const Vec2& p, double vp, const Vec2& q, double vq, double level) {
  const double t = (level - vp) / (vq - vp);
  return p + t * (q - p);
}

}  // namespace

std::vector<ContourSegment> contour_segments(const HeightGrid& field, double level) {
  std::vector<ContourSegment> out;
  if (field.columns() < 2 || field.rows() < 2) return out;
  for (std::size_t j = 0; j + 1 < field.rows(); ++j) {
    for (std::size_t i = 0; i + 1 < field.columns(); ++i) {
      // Corners counter-clockwise from the lower left: 0 (i,j), 1 (i+1,j), 2 (i+1,j+1), 3 (i,j+1).
      const double v[4] = {field.at(i, j), field.at(i + 1, j), field.at(i + 1, j + 1), field.at(i, j + 1)};
      const Vec2 p[4] = {{field.node_x_m(i), field.node_y_m(j)},
                         {field.node_x_m(i + 1), field.node_y_m(j)},
                         {field.node_x_m(i + 1), field.node_y_m(j + 1)},
                         {field.node_x_m(i), field.node_y_m(j + 1)}};
      int mask = 0;
      for (int k = 0; k < 4; ++k) {
        if (v[k] >= level) mask |= 1 << k;
      }
      if (mask == 0 || mask == 15) continue;
      // Edge k joins corner k and corner k+1; collect the crossed edges in order.
      Vec2 points[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        const int n = (k + 1) % 4;
        if (((mask >> k) & 1) != ((mask >> n) & 1)) { points[count++] = crossing(p[k], v[k], p[n], v[n], level); }
      }
      if (count == 2) {
        out.push_back({points[0], points[1]});
      } else if (count == 4) {
        // Saddle: the centre decides whether the high corners connect through the middle.
        const double centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        const bool corner0_high = (mask & 1) != 0;
        if ((centre >= level) == corner0_high) {
          // Corner 0's region joins corner 2's: cut off corners 1 and 3.
          out.push_back({points[0], points[1]});
          out.push_back({points[2], points[3]});
        } else {
          out.push_back({points[3], points[0]});
          out.push_back({points[1], points[2]});
        }
      }
    }
  }
  return out;
}

}  // namespace uavplan::plot
