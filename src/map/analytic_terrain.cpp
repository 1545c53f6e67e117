#include "uavplan/map/analytic_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "uavplan/map/cell_raises.hpp"
#include "uavplan/map/height_grid.hpp"

namespace uavplan {

namespace {

// The parts of eq. 8 that depend on x or y alone, and the sum. height_m and sample_nodes
// both go through these, so the formula at a node is the same bit for bit either way.
struct BaseColumn {
  double x, sin_x;
};
struct BaseRow {
  double y, sin_y_a, cos_y;
};

BaseColumn base_column(const BaseTerrain&, double x) { return {x, std::sin(x)}; }
BaseRow base_row(const BaseTerrain& t, double y) { return {y, std::sin(y + t.a), std::cos(y)}; }

double base_value(const BaseTerrain& t, const BaseColumn& c, const BaseRow& r) {
  const double radius = std::sqrt(c.x * c.x + r.y * r.y);
  const double z1 =
      r.sin_y_a + t.b * c.sin_x + t.c * std::cos(t.d * radius) + t.e * r.cos_y + t.f * std::sin(t.g * radius);
  return t.scale_m * (z1 + t.offset);
}

double peak_factor(double offset_m, double decay_m) {
  const double u = offset_m / decay_m;
  return std::exp(-u * u);
}

// ---- cell bounds (cell_raises.hpp) ----

/// A peak's factor exp(-u^2) over one cell's interval along an axis, given its values at
/// the interval's two nodes, in the forms the cell bounds take.
struct PeakInterval {
  double up;    ///< the factor whose product along both axes is the peak's maximum over a cell
  double low;   ///< ... and the lowest of its four corners
  double near;  ///< the factor's largest value on the interval: at the u nearest 0
  double bend;  ///< a bound of |d^2/du^2 exp(-u^2)| = |4u^2 - 2| exp(-u^2) on the interval
};

PeakInterval peak_interval(double a_m, double b_m, const Peak& p, double centre_m, double decay_m, double f_a,
                           double f_b) {
  // exp(-u^2) falls off from u = 0: its largest value on the interval is at the point
  // nearest the centre, its smallest at an end. For a positive height the peak's maximum
  // over a cell is at the cell's point nearest the centre and its lowest corner at the
  // farthest; a negative one the other way round.
  const double u = (std::clamp(centre_m, a_m, b_m) - centre_m) / decay_m;
  const double near = std::exp(-u * u);
  const double far = std::min(f_a, f_b), high_end = std::max(f_a, f_b);
  // |4u^2 - 2| e^-u^2 <= (4u^2 + 2) e^-u^2, which decreases once u^2 >= 1/2, so over the
  // interval it is at most its value at the u nearest 0; and |4u^2 - 2| e^-u^2 is at most 2
  // anywhere (at u = 0).
  const double bend = u * u >= 0.5 ? std::min(2.0, (4.0 * u * u + 2.0) * near) : 2.0;
  return p.height_m >= 0.0 ? PeakInterval{near, far, near, bend} : PeakInterval{far, high_end, near, bend};
}

/// Cell raises for eq. 8. Its second derivatives, in formula units: sin(Y + a) gives
/// |f_YY| <= 1, b sin X |f_XX| <= |b|, e cos Y |f_YY| <= |e|; a radial term phi(rho) has
/// phi_XX = phi'' X^2/rho^2 + (phi'/rho) Y^2/rho^2, so |phi_XX| <= max(|phi''|, |phi'|/rho)
/// (likewise phi_YY): for c cos(d rho) that is |c| d^2 (|sin t| <= |t|), smooth at the
/// origin. The last term, f sin(g rho) = s sin(|g| rho) with s = f sign(g), is a cone at
/// the origin: |phi'|/rho = |f g| |cos(g rho)| / rho is unbounded there. It is split into
/// the cone s |g| rho and the rest s (sin t - t), t = |g| rho, whose bound is |f| g^2
/// (|sin t| <= 1, (1 - cos t) / t < 1) everywhere. Where s >= 0 the cone is convex and a
/// bilinear interpolant, a convex blend of corners whose centroid is the point, is at or
/// above any convex function (Jensen): it needs no raise. Where s < 0 it needs one: the
/// smaller of |s g| (rho_XX + rho_YY = 1/rho) at the cell's rho_min, and its variation
/// |s g| (rho_max - rho_min) over the cell (finite at the tip); or, where that is larger,
/// the bound of the whole term, |f| max(g^2, |g| / rho_min) per axis.
class BaseCellRaise {
 public:
  BaseCellRaise(const BaseTerrain& t, double unit_m, double spacing_m) : unit_m_(unit_m) {
    const double k = interpolation_error_bound_m(spacing_m, 1.0, 0.0);  // h^2/8
    const double per_unit2 = std::abs(t.scale_m) / (unit_m * unit_m);
    g_ = std::abs(t.g);
    const double cone_rest = 2.0 * std::abs(t.f) * g_ * g_;
    steady_m_ = k * per_unit2 * (std::abs(t.b) + 1.0 + std::abs(t.e) + 2.0 * std::abs(t.c) * t.d * t.d + cone_rest);
    // The cone's slope |s g| in metres per formula unit; a peak (needs a raise) when s < 0.
    const double s = t.scale_m * t.f * (t.g < 0.0 ? -1.0 : 1.0);
    peaked_ = s < 0.0 && g_ > 0.0;
    slope_m_ = std::abs(s) * g_;
    curvature_m_ = k * slope_m_ / (unit_m * unit_m);  // times 1 / rho_min: the cone's own bound
    whole_per_bend_m_ = k * per_unit2 * 2.0 * std::abs(t.f);
    rest_m_ = k * per_unit2 * cone_rest;
  }

  /// The raise of the cell [x0, x1] x [y0, y1] (metres).
  double of_cell(double x0, double x1, double y0, double y1) const {
    if (!peaked_) return steady_m_;
    const double xn = std::clamp(0.0, x0, x1) / unit_m_, yn = std::clamp(0.0, y0, y1) / unit_m_;
    const double xf = (std::abs(x0) > std::abs(x1) ? x0 : x1) / unit_m_;
    const double yf = (std::abs(y0) > std::abs(y1) ? y0 : y1) / unit_m_;
    const double rho_min = std::sqrt(xn * xn + yn * yn), rho_max = std::sqrt(xf * xf + yf * yf);
    // Beyond rho = 1/|g| the whole term bends no more than the rest allows: steady_m_.
    if (rho_min * g_ >= 1.0) return steady_m_;
    const double cone = std::min(curvature_m_ / rho_min, slope_m_ * (rho_max - rho_min));  // rho_min 0: the variation
    const double whole = whole_per_bend_m_ * g_ / rho_min;
    return steady_m_ - rest_m_ + std::min(whole, rest_m_ + cone);
  }

 private:
  double unit_m_;
  double g_ = 0.0;
  double steady_m_ = 0.0;  ///< the smooth terms' and the cone's rest, everywhere
  bool peaked_ = false;
  double slope_m_ = 0.0;
  double curvature_m_ = 0.0;
  double whole_per_bend_m_ = 0.0;
  double rest_m_ = 0.0;
};

}  // namespace

void TerrainSource::sample_nodes(HeightGrid& grid) const {
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    for (std::size_t i = 0; i < grid.columns(); ++i) grid.at(i, j) = height_m(grid.node_x_m(i), grid.node_y_m(j));
  }
}

void TerrainSource::sample_low_nodes(HeightGrid& grid) const { TerrainSource::sample_nodes(grid); }

AnalyticTerrain::AnalyticTerrain(std::optional<BaseTerrain> base, std::vector<Peak> peaks, double horizontal_unit_m)
    : base_(std::move(base)), peaks_(std::move(peaks)), unit_m_(horizontal_unit_m) {}

double AnalyticTerrain::base_height_m(double x_m, double y_m) const {
  if (!base_) return 0.0;
  return base_value(*base_, base_column(*base_, x_m / unit_m_), base_row(*base_, y_m / unit_m_));
}

double AnalyticTerrain::peaks_height_m(double x_m, double y_m) const {
  double z2 = 0.0;
  for (const Peak& p : peaks_) {
    z2 += p.height_m * (peak_factor(x_m - p.x_m, p.x_decay_m) * peak_factor(y_m - p.y_m, p.y_decay_m));
  }
  return z2;
}

double AnalyticTerrain::height_m(double x_m, double y_m) const {
  return std::max(base_height_m(x_m, y_m), peaks_height_m(x_m, y_m));
}

template <class Z2, class Emit>
void AnalyticTerrain::bound_layers(const HeightGrid& shape, const NodeWindow& w, Z2&& z2, Emit&& emit) const {
  const std::size_t nx = w.i1 - w.i0 + 1, ny = w.j1 - w.j0 + 1, np = peaks_.size();
  const double k = interpolation_error_bound_m(shape.spacing_m(), 1.0, 0.0);  // h^2/8
  // Positions from the map's own node indices, so that a window's nodes are where the
  // whole grid's are, bit for bit.
  const auto node_x = [&](std::size_t i) { return shape.node_x_m(w.i0 + i); };
  const auto node_y = [&](std::size_t j) { return shape.node_y_m(w.j0 + j); };
  // Per peak, its factor at every column and at every row (peak-fastest: the loops over
  // a node's or a cell's peaks read them in a row).
  std::vector<double> fx(np * nx), fy(np * ny);
  std::vector<BaseColumn> columns;
  for (std::size_t i = 0; i < nx; ++i) {
    const double x_m = node_x(i);
    for (std::size_t p = 0; p < np; ++p) fx[i * np + p] = peak_factor(x_m - peaks_[p].x_m, peaks_[p].x_decay_m);
    if (base_) columns.push_back(base_column(*base_, x_m / unit_m_));
  }
  for (std::size_t j = 0; j < ny; ++j) {
    const double y_m = node_y(j);
    for (std::size_t p = 0; p < np; ++p) fy[j * np + p] = peak_factor(y_m - peaks_[p].y_m, peaks_[p].y_decay_m);
  }
  // Eq. 9 at every node first: a cell's bound needs the sum at its four corners.
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      double z2_sum = 0.0;
      for (std::size_t p = 0; p < np; ++p) z2_sum += peaks_[p].height_m * (fx[i * np + p] * fy[j * np + p]);
      z2(i, j) = z2_sum;
    }
  }

  // The peaks' cell bounds are separable too: per cell column and per cell row, each
  // peak's factors (PeakInterval), the row's scaled by the peak's height.
  struct ColumnPart {
    double up, low, near_x, bend_x;  // PeakInterval's, bend / x_s^2
  };
  struct RowPart {
    double up_h, low_h, near_k, bend_k;  // h up, h low, k |h| near, k |h| bend / y_s^2 (k = h^2/8)
  };
  const std::size_t cx = nx - 1, cy = ny - 1;
  std::vector<ColumnPart> cell_columns(np * cx);
  std::vector<RowPart> cell_rows(np * cy);
  for (std::size_t i = 0; i < cx; ++i) {
    for (std::size_t p = 0; p < np; ++p) {
      const Peak& pk = peaks_[p];
      const PeakInterval v =
          peak_interval(node_x(i), node_x(i + 1), pk, pk.x_m, pk.x_decay_m, fx[i * np + p], fx[(i + 1) * np + p]);
      const double xs2 = pk.x_decay_m * pk.x_decay_m;
      cell_columns[i * np + p] = {v.up, v.low, v.near, v.bend / xs2};
    }
  }
  for (std::size_t j = 0; j < cy; ++j) {
    for (std::size_t p = 0; p < np; ++p) {
      const Peak& pk = peaks_[p];
      const PeakInterval v =
          peak_interval(node_y(j), node_y(j + 1), pk, pk.y_m, pk.y_decay_m, fy[j * np + p], fy[(j + 1) * np + p]);
      const double a = k * std::abs(pk.height_m);
      const double ys2 = pk.y_decay_m * pk.y_decay_m;
      cell_rows[j * np + p] = {pk.height_m * v.up, pk.height_m * v.low, a * v.near, a * v.bend / ys2};
    }
  }

  CellRaiseRows peak_raises(cx, cy), base_raises(cx, cy);
  std::vector<double> z1_row(nx, 0.0), z2_row(nx, 0.0);
  const BaseCellRaise base_raise(base_.value_or(BaseTerrain{}), unit_m_, shape.spacing_m());
  for (std::size_t j = 0; j < ny; ++j) {
    // Rows j and j + 1 still hold eq. 9's sum: row j is written below, after this.
    if (j < cy && np > 0) {
      const std::span<double> e2 = peak_raises.cells();
      for (std::size_t i = 0; i < cx; ++i) {
        // Per peak the smaller of its curvature bound (|f_xx| <= |h|/x_s^2 bend_x near_y,
        // f_yy likewise) and its maximum less its lowest corner; for the sum, also the
        // sum of the maxima less the sum's lowest corner.
        double each = 0.0, top = 0.0;
        const ColumnPart* c = &cell_columns[i * np];
        const RowPart* r = &cell_rows[j * np];
        for (std::size_t p = 0; p < np; ++p) {
          const double up = c[p].up * r[p].up_h;
          top += up;
          each += std::min(c[p].bend_x * r[p].near_k + c[p].near_x * r[p].bend_k, up - c[p].low * r[p].low_h);
        }
        const double lowest = std::min({z2(i, j), z2(i + 1, j), z2(i, j + 1), z2(i + 1, j + 1)});
        const double least = std::min(each, top - lowest);
        e2[i] = least < 0.0 ? 0.0 : least;
      }
    }
    if (j < cy && base_) {
      const std::span<double> e1 = base_raises.cells();
      for (std::size_t i = 0; i < cx; ++i) {
        e1[i] = base_raise.of_cell(node_x(i), node_x(i + 1), node_y(j), node_y(j + 1));
      }
    }
    const std::span<const double> r2 = peak_raises.node_row(j);
    const std::span<const double> r1 = base_raises.node_row(j);
    const BaseRow row = base_ ? base_row(*base_, node_y(j) / unit_m_) : BaseRow{};
    for (std::size_t i = 0; i < nx; ++i) {
      z2_row[i] = z2(i, j) + r2[i];
      z1_row[i] = base_ ? base_value(*base_, columns[i], row) + r1[i] : 0.0;
    }
    // Row j of eq. 9's sum is read no more (cell row j read rows j and j + 1 above).
    emit(w.j0 + j, std::span<const double>(z1_row), std::span<const double>(z2_row));
  }
}

AnalyticTerrain::NodeWindow AnalyticTerrain::whole(const HeightGrid& grid) {
  return {0, grid.columns() - 1, 0, grid.rows() - 1};
}

AnalyticTerrain::NodeWindow AnalyticTerrain::grown(const HeightGrid& shape, const NodeWindow& w, std::size_t by) {
  // A node's bound reads the cells it is a corner of, and their corners: nodes a ring
  // out; the low envelope reads the bounds of its cells' corners, two rings out.
  return {w.i0 > by ? w.i0 - by : 0, std::min(w.i1 + by, shape.columns() - 1), w.j0 > by ? w.j0 - by : 0,
          std::min(w.j1 + by, shape.rows() - 1)};
}

void AnalyticTerrain::sample_nodes(HeightGrid& grid) const {
  if (peaks_.empty() && !base_) {  // flat at the datum (a city): nothing to bound
    for (std::size_t j = 0; j < grid.rows(); ++j)
      for (std::size_t i = 0; i < grid.columns(); ++i) grid.at(i, j) = 0.0;
    return;
  }
  // Eq. 9's sum is held in the grid itself until its row is written: no second grid.
  const auto held_sum = [&grid](std::size_t i, std::size_t j) -> double& { return grid.at(i, j); };
  bound_layers(grid, whole(grid), held_sum,
               [&grid](std::size_t j, std::span<const double> z1, std::span<const double> z2) {
                 // max(z1, z2) node by node: the interpolant is monotone, so the max of two node
                 // values that each bound their layer bounds the max of the layers.
                 for (std::size_t i = 0; i < z1.size(); ++i) grid.at(i, j) = std::max(z1[i], z2[i]);
               });
}

void AnalyticTerrain::sample_nodes_in(const NodeWindow& tile, HeightGrid& out) const {
  if (peaks_.empty() && !base_) {
    for (std::size_t j = tile.j0; j <= tile.j1; ++j)
      for (std::size_t i = tile.i0; i <= tile.i1; ++i) out.set_keeping_summary(i, j, 0.0);
    return;
  }
  const NodeWindow w = grown(out, tile, 1);
  const std::size_t width = w.i1 - w.i0 + 1;
  std::vector<double> sum(width * (w.j1 - w.j0 + 1));
  const auto held_sum = [&](std::size_t i, std::size_t j) -> double& { return sum[j * width + i]; };
  bound_layers(out, w, held_sum, [&](std::size_t j, std::span<const double> z1, std::span<const double> z2) {
    if (j < tile.j0 || j > tile.j1) return;
    for (std::size_t i = tile.i0; i <= tile.i1; ++i) {
      out.set_keeping_summary(i, j, std::max(z1[i - w.i0], z2[i - w.i0]));
    }
  });
}

namespace {

/// The low envelope of max(z1, z2) from the low envelopes L1, L2 of the two layers, node
/// rows in order (each row once), into the grid a row behind. Bilinear interpolation is
/// monotone but I(max(L1, L2)) may exceed max(z1, z2) where the layers' order changes
/// between a cell's corners; by no more, though, than the smaller of the two layers'
/// largest leads over each other at the corners, d(C): I(max(a, b)) = I(a) + I((b - a)+)
/// <= I(a) + max (b - a)+, and likewise with a and b swapped, while I(L_k) <= z_k. So each
/// node takes max(L1, L2) less the largest d of the cells it is a corner of (0 where one
/// layer is at or above the other at every corner: most of a map).
/// Over a window of nx x ny nodes, rows numbered from the window's first: out(i, j, v)
/// takes node (i, j)'s value.
template <class Out>
class LowLayerMerge {
 public:
  LowLayerMerge(std::size_t nx, std::size_t ny, Out out)
      : out_(std::move(out)), nx_(nx), ny_(ny), l1_(3 * nx_), l2_(3 * nx_), lowerings_(nx_ - 1, ny_ - 1) {}

  /// Node row j of both layers' low envelopes.
  void add_row(std::size_t j, std::span<const double> l1, std::span<const double> l2) {
    std::copy(l1.begin(), l1.end(), l1_.begin() + std::ptrdiff_t((j % 3) * nx_));
    std::copy(l2.begin(), l2.end(), l2_.begin() + std::ptrdiff_t((j % 3) * nx_));
    if (j == 0) {
      if (ny_ == 1) write_row(0, lowerings_.node_row(0));  // a grid of one row (no cells)
      return;
    }
    cell_row(j - 1);
    write_row(j - 1, lowerings_.node_row(j - 1));
    if (j + 1 == ny_) write_row(j, lowerings_.node_row(j));
  }

 private:
  const double* row1(std::size_t j) const noexcept { return &l1_[(j % 3) * nx_]; }
  const double* row2(std::size_t j) const noexcept { return &l2_[(j % 3) * nx_]; }

  /// d(C) of each cell of cell row c (node rows c and c + 1).
  void cell_row(std::size_t c) {
    const double *a1 = row1(c), *b1 = row1(c + 1), *a2 = row2(c), *b2 = row2(c + 1);
    const std::span<double> out = lowerings_.cells();
    for (std::size_t i = 0; i + 1 < nx_; ++i) {
      const double lead[4] = {a1[i] - a2[i], a1[i + 1] - a2[i + 1], b1[i] - b2[i], b1[i + 1] - b2[i + 1]};
      double one = 0.0, two = 0.0;  // L1's largest lead over L2, and L2's over L1
      bool known = true;
      for (const double d : lead) one = std::max(one, d), two = std::max(two, -d), known = known && d == d;
      // A NaN (a NaN layer) is unbounded for CellRaiseRows.
      out[i] = known ? std::min(one, two) : std::numeric_limits<double>::quiet_NaN();
    }
  }

  void write_row(std::size_t j, std::span<const double> lowering) {
    const double *l1 = row1(j), *l2 = row2(j);
    for (std::size_t i = 0; i < nx_; ++i) {
      // std::max would drop a NaN layer: a node with one has no bound.
      const double top =
          l1[i] == l1[i] && l2[i] == l2[i] ? std::max(l1[i], l2[i]) : std::numeric_limits<double>::quiet_NaN();
      out_(i, j, top - lowering[i]);
    }
  }

  Out out_;
  std::size_t nx_, ny_;
  std::vector<double> l1_, l2_;  ///< three node rows of each layer, a ring
  CellRaiseRows lowerings_;      ///< the cells' d, as raises are
};

}  // namespace

void AnalyticTerrain::sample_low_nodes(HeightGrid& grid) const {
  if (peaks_.empty() && !base_) {  // flat at the datum: exact
    for (std::size_t j = 0; j < grid.rows(); ++j)
      for (std::size_t i = 0; i < grid.columns(); ++i) grid.at(i, j) = 0.0;
    return;
  }
  const AnalyticTerrain negated = negated_layers();
  const auto out = [&grid](std::size_t i, std::size_t j, double v) { grid.at(i, j) = v; };
  LowLayerMerge merge(grid.columns(), grid.rows(), out);
  std::vector<double> l1(grid.columns()), l2(grid.columns());
  // Eq. 9's sum of the negated peaks is held in the grid until the merge writes its row
  // (a row behind the bounds, which have read it by then).
  const auto held_sum = [&grid](std::size_t i, std::size_t j) -> double& { return grid.at(i, j); };
  negated.bound_layers(grid, whole(grid), held_sum,
                       [&](std::size_t j, std::span<const double> z1, std::span<const double> z2) {
                         for (std::size_t i = 0; i < z1.size(); ++i) {
                           l1[i] = 0.0 - z1[i];  // 0.0 - v, not -v: no negative zeros
                           l2[i] = 0.0 - z2[i];
                         }
                         merge.add_row(j, l1, l2);
                       });
}

void AnalyticTerrain::sample_low_nodes_in(const NodeWindow& tile, HeightGrid& out) const {
  if (peaks_.empty() && !base_) {
    for (std::size_t j = tile.j0; j <= tile.j1; ++j)
      for (std::size_t i = tile.i0; i <= tile.i1; ++i) out.set_keeping_summary(i, j, 0.0);
    return;
  }
  const AnalyticTerrain negated = negated_layers();
  const NodeWindow w = grown(out, tile, 2);
  const std::size_t width = w.i1 - w.i0 + 1, depth = w.j1 - w.j0 + 1;
  const auto write = [&](std::size_t i, std::size_t j, double v) {
    i += w.i0, j += w.j0;
    if (i >= tile.i0 && i <= tile.i1 && j >= tile.j0 && j <= tile.j1) out.set_keeping_summary(i, j, v);
  };
  LowLayerMerge merge(width, depth, write);
  std::vector<double> l1(width), l2(width), sum(width * depth);
  const auto held_sum = [&](std::size_t i, std::size_t j) -> double& { return sum[j * width + i]; };
  negated.bound_layers(out, w, held_sum, [&](std::size_t j, std::span<const double> z1, std::span<const double> z2) {
    for (std::size_t i = 0; i < width; ++i) {
      l1[i] = 0.0 - z1[i];
      l2[i] = 0.0 - z2[i];
    }
    merge.add_row(j - w.j0, l1, l2);
  });
}

AnalyticTerrain AnalyticTerrain::negated_layers() const {
  // Each layer's low envelope is minus the upper bound of the layer negated: eq. 8 with
  // its scale negated, eq. 9 with every height negated (exactly -z1 and -z2 at the nodes,
  // the sign of a product being exact). Where eq. 8's cone is a pit it now needs the
  // lowering a peak needed, and the other way round.
  std::optional<BaseTerrain> base = base_;
  if (base) base->scale_m = -base->scale_m;
  std::vector<Peak> peaks = peaks_;
  for (Peak& p : peaks) p.height_m = -p.height_m;
  return AnalyticTerrain(base, std::move(peaks), unit_m_);
}

AnalyticGroundFiller::AnalyticGroundFiller(AnalyticTerrain terrain, Envelope envelope)
    : terrain_(std::move(terrain)), envelope_(envelope) {}

void AnalyticGroundFiller::fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const {
  // The whole grid in place, its eq. 9 sums held in its own nodes (8 B a node): a window
  // of it would hold them in a second grid as large.
  if (i0 == 0 && j0 == 0 && i1 + 1 == out.columns() && j1 + 1 == out.rows()) {
    if (envelope_ == Envelope::low) {
      terrain_.sample_low_nodes(out);
    } else {
      terrain_.sample_nodes(out);
    }
    return;
  }
  const AnalyticTerrain::NodeWindow tile{i0, i1, j0, j1};
  if (envelope_ == Envelope::low) {
    terrain_.sample_low_nodes_in(tile, out);
  } else {
    terrain_.sample_nodes_in(tile, out);
  }
}

}  // namespace uavplan
