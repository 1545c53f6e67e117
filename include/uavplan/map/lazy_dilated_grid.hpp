#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/grid_dilation.hpp"
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/tile_filler.hpp"

namespace uavplan {

/// The dilation of a height field (dilate_height_grid), computed a tile of nodes at a time
/// when a query first reads there (or any grid a TileFiller writes a tile at a time: a
/// raster's low envelope). A flight's maps are read along a corridor: the judge's
/// map along the flown track, the flight's map round a pop-up after it is fused, a search's
/// map where the search went, so most of a grid is never dilated at all. Every node read
/// holds exactly the value the whole dilation gives it, and the block summary over it is
/// the one HeightGrid::rebuild_summary would build: queries answer bit for bit the same.
///
/// Reads may come from several threads at once, as with any const object: tiles are filled
/// under a lock and published with release stores. (A campaign's flights share the planning
/// map, whose grid is dilated whole when built and so never written by a read; the maps
/// derived in flight are each flight's own.) Changes (reset, forget) are not thread-safe,
/// like any non-const call.
///
/// The field may itself be filled where read (a lazily fused layer, LazyFusedLayer): a
/// tile is then dilated once that source is filled over every node its dilation reads, the
/// source's lock taken under this one's (never the other way round).
///
/// A copy of a grid dilated everywhere shares its nodes (a flight's map and a judge's are
/// copies of the planning map, and most never change its floor): a shared grid is never
/// written, since reads write only a grid that is not yet dilated everywhere, and reset()
/// and forget() give this copy nodes of its own first. A copy of a grid not yet dilated
/// everywhere starts with nothing dilated (the owner's copy has the same field, so the same
/// values come back where it reads): a planning map dilated along its search corridor is
/// not copied whole for each flight.
class LazyDilatedGrid {
 public:
  /// Tiles are this many summary blocks wide, so a tile's blocks are its own.
  static constexpr std::size_t tile_blocks = 4;
  static constexpr std::size_t tile_nodes = tile_blocks * HeightGrid::summary_block;

  LazyDilatedGrid() = default;
  LazyDilatedGrid(const LazyDilatedGrid& other);
  LazyDilatedGrid& operator=(const LazyDilatedGrid& other);
  LazyDilatedGrid(LazyDilatedGrid&& other) noexcept;
  LazyDilatedGrid& operator=(LazyDilatedGrid&& other) noexcept;
  ~LazyDilatedGrid() = default;

  /// The dilation of `field` by radius_m, nothing computed yet. Every later call takes
  /// the same field (the owner's), changed only between calls to forget().
  void reset(const HeightGrid& field, double radius_m);
  /// A grid of `shape`'s shape whose nodes `filler` writes a tile at a time where a query
  /// first reads (a raster's low envelope); the field the queries pass is then only the
  /// shape (pass `shape` itself), and forget() is not used.
  void reset(std::shared_ptr<const TileFiller> filler, const HeightGrid& shape);
  /// The dilation by radius_m of the grid `source` fills where it is read; the field the
  /// queries pass is then only the shape (pass `shape` itself).
  void reset(std::shared_ptr<const LazyDilatedGrid> source, const HeightGrid& shape, double radius_m);
  /// The field changed inside `box`: the nodes whose dilation that can alter are computed
  /// again when next read.
  void forget(const HeightGrid& field, const MapBounds& box);
  /// forget(), the field now being `source`'s (null: `field` itself): the tiles outside the
  /// reach of `box` keep the dilation of the old field, whose nodes there are the new ones.
  void forget(const HeightGrid& field, const MapBounds& box, std::shared_ptr<const LazyDilatedGrid> source);
  /// The grid, exact at every node a query over `box` reads: the nodes of the cells it
  /// meets and those of the summary blocks over them (bilinear, max_on_piece and
  /// summary_max_in within the box read nothing else).
  const HeightGrid& over(const HeightGrid& field, const MapBounds& box) const {
    // Inline: the hot queries (a point's floor) come here, mostly once all is dilated.
    if (all_ready_.load(std::memory_order_acquire)) return *grid_;
    return over_tiles(field, box);
  }
  /// The grid, exact at every node a query along the piece reads (max_on_piece): over() the
  /// piece's horizontal box, or for a long diagonal line, whose box is too large for the
  /// block summary to be read (more than HeightGrid::max_summary_blocks blocks), the tiles
  /// along the line alone (a search's straight line across a country would otherwise dilate
  /// the rectangle it spans). Computed only if the grid is not yet dilated everywhere.
  const HeightGrid& over(const HeightGrid& field, const PathPiece& piece) const {
    if (all_ready_.load(std::memory_order_acquire)) return *grid_;
    return over_piece(field, piece);
  }
  /// Whether a box is one over() would rather not fill whole: at least five summary blocks
  /// each way (so more than HeightGrid::max_summary_blocks of them, and the block summary
  /// over it is never read) and not dilated everywhere yet.
  bool too_wide_to_fill(const MapBounds& box) const noexcept {
    if (all_ready_.load(std::memory_order_acquire) || tile_columns_ == 0) return false;
    const double wide_m = 5.0 * double(HeightGrid::summary_block) * grid_->spacing_m();
    return box.width_m() >= wide_m && box.depth_m() >= wide_m;
  }
  /// The grid, exact at the nodes a bilinear query at (x, y) reads: over() for a point,
  /// checked with one flag (the hot query: a point's floor).
  const HeightGrid& at_point(const HeightGrid& field, double x_m, double y_m) const {
    if (all_ready_.load(std::memory_order_acquire)) return *grid_;
    // Outside the grid the bilinear reads the nearest edge nodes: those of the edge tile.
    if (tile_columns_ != 0) {  // reset, so grid_ is set
      const MapBounds& b = grid_->bounds();
      const double fx = (x_m - b.x_min_m) * tiles_per_m_, fy = (y_m - b.y_min_m) * tiles_per_m_;
      if (fx == fx && fy == fy) {  // not NaN
        const std::size_t t = tile_of(fy, tile_rows_) * tile_columns_ + tile_of(fx, tile_columns_);
        if (around_ready_[t].load(std::memory_order_acquire)) return *grid_;
      }
    }
    return over_tiles(field, MapBounds{x_m, x_m, y_m, y_m});
  }
  /// The grid, exact everywhere.
  const HeightGrid& everywhere(const HeightGrid& field) const;
  /// Whether every tile is dilated (a query then checks nothing).
  bool dilated_everywhere() const noexcept { return all_ready_.load(std::memory_order_acquire); }
  /// The box within which the field can change the dilation of the nodes inside `box`.
  MapBounds reach(const MapBounds& box) const { return dilator_.reach(box); }
  /// Tiles filled so far, and in all (for tests and reports).
  std::size_t tiles_filled() const;
  std::size_t tile_count() const noexcept { return tile_columns_ * tile_rows_; }

 private:
  void copy_from(const LazyDilatedGrid& other);
  /// The nodes, or an empty grid before the first reset (and once moved from).
  const HeightGrid& nodes() const noexcept;
  void forget_shape() noexcept;
  /// The whole grid in one pass, when nothing is ready yet (under the lock).
  void fill_whole(const HeightGrid& field) const;
  /// What the tiles [ti0, ti1] x [tj0, tj1] are dilated from: `field`, or the source once
  /// it is filled over every node their dilation reads (under the lock).
  const HeightGrid& field_of_tiles(const HeightGrid& field, std::size_t ti0, std::size_t ti1, std::size_t tj0,
                                   std::size_t tj1) const;
  const HeightGrid& over_tiles(const HeightGrid& field, const MapBounds& box) const;
  const HeightGrid& over_piece(const HeightGrid& field, const PathPiece& piece) const;
  /// The tile along an axis of `tiles` holding position f (in tiles), clamped.
  static std::size_t tile_of(double f, std::size_t tiles) noexcept {
    return f > 0.0 ? std::size_t(std::int64_t(f < double(tiles - 1) ? f : double(tiles - 1))) : std::size_t{0};
  }
  /// around_ready_[t] = tile t and its eight neighbours are ready, under the lock.
  void update_around(std::size_t ti, std::size_t tj) const noexcept;
  bool ready(std::size_t ti, std::size_t tj) const noexcept {
    return ready_[tj * tile_columns_ + ti].load(std::memory_order_acquire) != 0;
  }
  /// Fills tiles [ti0, ti1] x [tj0, tj1] that are not ready, under the lock.
  void fill(const HeightGrid& field, std::size_t ti0, std::size_t ti1, std::size_t tj0, std::size_t tj1) const;
  /// Tiles holding nodes [n0, n1] along an axis of `tiles` tiles.
  static void tile_span(std::size_t n0, std::size_t n1, std::size_t tiles, std::size_t& t0, std::size_t& t1) noexcept;

  GridDilator dilator_;
  std::shared_ptr<const TileFiller> filler_;       ///< the nodes' source instead of the dilation, if set
  std::shared_ptr<const LazyDilatedGrid> source_;  ///< the field, filled where read, if set
  /// Shared between copies only while dilated everywhere (never written then); null before
  /// the first reset. Reads fill the nodes of a grid that is not shared.
  std::shared_ptr<HeightGrid> grid_;
  std::size_t tile_columns_ = 0;
  std::size_t tile_rows_ = 0;
  double tiles_per_m_ = 0.0;  ///< 1 / a tile's width
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> ready_;
  /// Tile and its eight neighbours ready: a point query in the tile reads nothing else
  /// (the guard of over() is under a tile).
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> around_ready_;
  mutable std::vector<std::uint8_t> block_known_;  ///< under the lock
  mutable std::size_t ready_count_ = 0;            ///< under the lock
  mutable std::atomic<bool> all_ready_{false};
  mutable std::mutex lock_;
};

}  // namespace uavplan
