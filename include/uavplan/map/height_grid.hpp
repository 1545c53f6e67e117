#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/piece_extremum.hpp"
#include "uavplan/map/zero_page_allocator.hpp"
#include "uavplan/path/path_piece.hpp"

namespace uavplan {

/// Heights on a regular node grid covering the bounds: node (i, j) is at
/// (x_min + i * spacing, y_min + j * spacing). Queries between nodes are bilinear;
/// outside the bounds they clamp to the nearest edge node.
class HeightGrid {
 public:
  HeightGrid() = default;
  /// Every node fill_m. A grid of zeros touches no memory until it is written (its
  /// storage comes zeroed from calloc): a layer written in a few places, or a lazily
  /// dilated floor, costs page faults only where it is written.
  HeightGrid(const MapBounds& bounds, double spacing_m, double fill_m = 0.0);
  /// A grid of `other`'s bounds, spacing and node counts, every node zero (untouched).
  static HeightGrid zeros_shaped_like(const HeightGrid& other);
  /// For a grid about to be written whole (a raster resampled onto it), before the first
  /// write: its storage asks for 2 MB pages (advise_large_pages), so that writing it takes a
  /// page fault per 2 MB rather than per 4 KB. Never for a grid written where it is read.
  void prefer_large_pages() noexcept;

  std::size_t columns() const noexcept { return columns_; }  // along x
  std::size_t rows() const noexcept { return rows_; }        // along y
  double spacing_m() const noexcept { return spacing_m_; }
  const MapBounds& bounds() const noexcept { return bounds_; }

  double node_x_m(std::size_t i) const noexcept { return bounds_.x_min_m + double(i) * spacing_m_; }
  double node_y_m(std::size_t j) const noexcept { return bounds_.y_min_m + double(j) * spacing_m_; }
  /// Writing a node makes the block summary stale until rebuild_summary().
  double& at(std::size_t i, std::size_t j) noexcept {
    summary_stale_ = true;
    return values_[index(i, j)];
  }
  double at(std::size_t i, std::size_t j) const noexcept { return values_[index(i, j)]; }

  /// A grid of more than tiled_storage_min_nodes nodes stores them a square of
  /// storage_tile x storage_tile at a time (8 KB, two pages; LazyDilatedGrid's tile): a grid
  /// written along a corridor, as a floor dilated where it is read is, touches the pages of
  /// the tiles there, where rows of nodes would have it touch a page or two of every row it
  /// crosses (all of them, for a route along a map). A smaller grid keeps rows of nodes: it
  /// is read nearly everywhere anyway.
  static constexpr std::size_t storage_tile = 32;
  static constexpr double tiled_storage_min_nodes = 1048576.0;

  /// Inline: every map query comes here.
  double bilinear(double x_m, double y_m) const noexcept {
    const double u = std::clamp((x_m - bounds_.x_min_m) / spacing_m_, 0.0, double(columns_ - 1));
    const double v = std::clamp((y_m - bounds_.y_min_m) / spacing_m_, 0.0, double(rows_ - 1));
    // NaN in, NaN out, without casting NaN to an index (undefined behaviour).
    if (!(u == u && v == v)) return u + v;
    const auto i = std::min(static_cast<std::size_t>(u), columns_ >= 2 ? columns_ - 2 : 0);
    const auto j = std::min(static_cast<std::size_t>(v), rows_ >= 2 ? rows_ - 2 : 0);
    const std::size_t i1 = std::min(i + 1, columns_ - 1);
    const std::size_t j1 = std::min(j + 1, rows_ - 1);
    const double fu = u - double(i);
    const double fv = v - double(j);
    const double h00 = at(i, j), h10 = at(i1, j), h01 = at(i, j1), h11 = at(i1, j1);
    return (h00 * (1 - fu) + h10 * fu) * (1 - fv) + (h01 * (1 - fu) + h11 * fu) * fv;
  }
  /// Node index range [first, last] covering a box, clamped to the grid.
  void node_range(const MapBounds& box, std::size_t& i0, std::size_t& i1, std::size_t& j0,
                  std::size_t& j1) const noexcept;

  /// Largest node value of node_range(box): no bilinear query inside the box (or clamped
  /// into it) exceeds it.
  double max_node_in(const MapBounds& box) const noexcept;
  /// Smallest node value of node_range(box): no bilinear query inside the box (or clamped
  /// into it) is below it. A NaN node counts as -infinity (nothing is known to be above it).
  double min_node_in(const MapBounds& box) const noexcept;

  /// Largest value over u in [0, 1] of  field_sign * h(x(u), y(u)) + altitude_sign * z(u)
  /// along a piece (SPEC §4.1 "exact, not sampled"). On a line the walk visits every
  /// cell the line crosses, where the bilinear height along the line is a quadratic in u
  /// and so is the sum: its maximum is taken exactly. On an arc each cell's stretch is
  /// bounded from above with a curvature bound and bisected until within
  /// PieceQuery::arc_tolerance_m. NaN heights give +infinity: never "clear".
  PieceExtremum max_on_piece(const PathPiece& piece, double field_sign, double altitude_sign,
                             const PieceQuery& query) const noexcept;

  /// An upper bound of the bilinear surface over a box from the block summary, or +inf
  /// where it cannot tell (stale summary, a box reaching outside the grid or over more
  /// than max_summary_blocks blocks, a NaN node).
  double summary_max_in(const MapBounds& box) const noexcept;
  static constexpr std::size_t max_summary_blocks = 16;

  /// Recomputes the per-block minimum and maximum (blocks of summary_block cells) that let
  /// a decision skip the cell walk where a whole block cannot reach the threshold.
  void rebuild_summary();
  static constexpr std::size_t summary_block = 8;

  // For a writer that keeps the summary itself, a block at a time (LazyDilatedGrid): the
  // summary is then never stale as a whole, and a block it has not refreshed is unknown
  // (no bound, as for a NaN node).
  /// Writes a node and leaves the summary as it is.
  void set_keeping_summary(std::size_t i, std::size_t j, double v) noexcept { values_[index(i, j)] = v; }
  /// Every block unknown.
  void clear_summary();
  /// Block (bi, bj) from its nodes, or unknown again. Blocks are summary_block cells wide;
  /// block b holds nodes b * summary_block to (b + 1) * summary_block along each axis.
  void refresh_summary_block(std::size_t bi, std::size_t bj) noexcept;
  void forget_summary_block(std::size_t bi, std::size_t bj) noexcept;
  /// Blocks along x and y, once the summary is built or cleared.
  std::size_t summary_columns() const noexcept { return block_columns_; }
  std::size_t summary_rows() const noexcept { return block_rows_; }

  /// Number of nodes a grid over these bounds would have; checked before allocating.
  static double node_count(const MapBounds& bounds, double spacing_m) noexcept;

 private:
  MapBounds bounds_;
  double spacing_m_ = 1.0;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::size_t storage_tile_columns_ = 0;                   ///< 0: rows of nodes
  std::vector<double, ZeroPageAllocator<double>> values_;  ///< tile by tile, each row-major; or row by row

  static constexpr std::size_t tile_shift = 5;  // log2(storage_tile)
  static_assert(std::size_t{1} << tile_shift == storage_tile);
  std::size_t index(std::size_t i, std::size_t j) const noexcept {
    if (storage_tile_columns_ == 0) return j * columns_ + i;  // the same for every query of a grid: predicted
    constexpr std::size_t mask = storage_tile - 1;
    return (((j >> tile_shift) * storage_tile_columns_ + (i >> tile_shift)) << (2 * tile_shift)) |
           ((j & mask) << tile_shift) | (i & mask);
  }
  /// Sizes the storage for columns_ x rows_ (whole tiles), zeros from calloc.
  void size_storage();
  // Block summary: min and max of the nodes of each summary_block x summary_block cells.
  std::size_t block_columns_ = 0;
  std::size_t block_rows_ = 0;
  std::vector<double> block_min_;
  std::vector<double> block_max_;
  bool summary_stale_ = true;

  void size_summary();

  /// An upper bound of the piece's value from the block summary, or +inf where it cannot
  /// tell (stale summary, outside the grid, a long piece).
  double summary_bound(const PathPiece& piece, double fs, double zs) const noexcept;
  /// Largest of field_sign * the blocks' maxima (minima when negative) over a box, or +inf.
  double block_extreme(const MapBounds& box, double field_sign) const noexcept;

  struct CellPatch;
  CellPatch patch(std::size_t i, std::size_t j) const noexcept;
  bool cell_of(const Vec2& p, std::size_t& i, std::size_t& j) const noexcept;
  void max_on_line(const PathPiece& piece, double fs, double zs, const PieceQuery& q,
                   PieceExtremum& best) const noexcept;
  void max_on_arc(const PathPiece& piece, double fs, double zs, const PieceQuery& q,
                  PieceExtremum& best) const noexcept;
};

}  // namespace uavplan
