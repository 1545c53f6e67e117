#include "uavplan/map/lazy_dilated_grid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "uavplan/map/shared_grid.hpp"

namespace uavplan {

namespace {

constexpr std::size_t block = HeightGrid::summary_block;

/// Summary blocks holding a node of [n0, n1] along an axis (block b holds nodes b * block
/// to (b + 1) * block), clamped to `blocks`.
void block_span(std::size_t n0, std::size_t n1, std::size_t blocks, std::size_t& b0, std::size_t& b1) {
  b0 = n0 == 0 ? 0 : (n0 - 1) / block;
  b1 = std::min(n1 / block, blocks - 1);
}

/// The last node of tile t along an axis of `nodes` nodes (the last tile may be partial).
std::size_t last_node_of_tile(std::size_t t, std::size_t nodes) {
  return std::min((t + 1) * LazyDilatedGrid::tile_nodes, nodes) - 1;
}

}  // namespace

LazyDilatedGrid::LazyDilatedGrid(const LazyDilatedGrid& other) { copy_from(other); }

LazyDilatedGrid& LazyDilatedGrid::operator=(const LazyDilatedGrid& other) {
  if (this != &other) copy_from(other);
  return *this;
}

LazyDilatedGrid::LazyDilatedGrid(LazyDilatedGrid&& other) noexcept
    : dilator_(std::move(other.dilator_)),
      filler_(std::move(other.filler_)),
      source_(std::move(other.source_)),
      grid_(std::move(other.grid_)),
      tile_columns_(other.tile_columns_),
      tile_rows_(other.tile_rows_),
      tiles_per_m_(other.tiles_per_m_),
      ready_(std::move(other.ready_)),
      around_ready_(std::move(other.around_ready_)),
      block_known_(std::move(other.block_known_)),
      ready_count_(other.ready_count_),
      all_ready_(other.all_ready_.load()) {
  other.forget_shape();
}

LazyDilatedGrid& LazyDilatedGrid::operator=(LazyDilatedGrid&& other) noexcept {
  if (this == &other) return *this;
  dilator_ = std::move(other.dilator_);
  filler_ = std::move(other.filler_);
  source_ = std::move(other.source_);
  grid_ = std::move(other.grid_);
  tile_columns_ = other.tile_columns_;
  tile_rows_ = other.tile_rows_;
  tiles_per_m_ = other.tiles_per_m_;
  ready_ = std::move(other.ready_);
  around_ready_ = std::move(other.around_ready_);
  block_known_ = std::move(other.block_known_);
  all_ready_.store(other.all_ready_.load());
  ready_count_ = other.ready_count_;
  other.forget_shape();
  return *this;
}

void LazyDilatedGrid::forget_shape() noexcept {
  // Moved from: no tiles, so no query reads the flags it no longer has.
  tile_columns_ = tile_rows_ = 0;
  ready_count_ = 0;
  all_ready_.store(false, std::memory_order_relaxed);
}

const HeightGrid& LazyDilatedGrid::nodes() const noexcept {
  static const HeightGrid none;
  return grid_ ? *grid_ : none;
}

void LazyDilatedGrid::copy_from(const LazyDilatedGrid& other) {
  // A grid dilated everywhere is never written by reads, so its copies (a campaign's
  // flights each copy the planning map) need not wait for each other, and share its nodes.
  // One that is not starts again with nothing dilated: the owner's copy has the same field,
  // so the same values come back where the copy reads, and a large planning map dilated
  // along its search corridor (FloorBuild) is not copied whole (its pages, zero where
  // nothing was read, would all be touched) for a flight that reads another corridor.
  std::unique_lock guard(other.lock_, std::defer_lock);
  const bool shareable = other.all_ready_.load(std::memory_order_acquire);
  if (!shareable) guard.lock();
  dilator_ = other.dilator_;
  filler_ = other.filler_;
  source_ = other.source_;
  tile_columns_ = other.tile_columns_;
  tile_rows_ = other.tile_rows_;
  tiles_per_m_ = other.tiles_per_m_;
  const std::size_t tiles = tile_columns_ * tile_rows_;
  ready_ = tiles ? std::make_unique<std::atomic<std::uint8_t>[]>(tiles) : nullptr;
  around_ready_ = tiles ? std::make_unique<std::atomic<std::uint8_t>[]>(tiles) : nullptr;
  if (shareable || !other.grid_) {
    grid_ = other.grid_;
    for (std::size_t t = 0; t < tiles; ++t) {
      ready_[t].store(1, std::memory_order_relaxed);
      around_ready_[t].store(1, std::memory_order_relaxed);
    }
    block_known_ = other.block_known_;
    ready_count_ = other.ready_count_;
    all_ready_.store(other.all_ready_.load());
    return;
  }
  grid_ = std::make_shared<HeightGrid>(HeightGrid::zeros_shaped_like(*other.grid_));
  grid_->clear_summary();
  for (std::size_t t = 0; t < tiles; ++t) {
    ready_[t].store(0, std::memory_order_relaxed);
    around_ready_[t].store(0, std::memory_order_relaxed);
  }
  block_known_.assign(other.block_known_.size(), 0);
  ready_count_ = 0;
  all_ready_.store(tiles == 0, std::memory_order_release);
}

void LazyDilatedGrid::reset(std::shared_ptr<const TileFiller> filler, const HeightGrid& shape) {
  reset(shape, 0.0);
  filler_ = std::move(filler);
}

void LazyDilatedGrid::reset(std::shared_ptr<const LazyDilatedGrid> source, const HeightGrid& shape, double radius_m) {
  reset(shape, radius_m);
  source_ = std::move(source);
}

void LazyDilatedGrid::reset(const HeightGrid& field, double radius_m) {
  dilator_ = GridDilator(radius_m, field.spacing_m());
  filler_.reset();
  source_.reset();
  // The field's shape, zeros that touch no page: every node is written before it is
  // read, and a lazy floor is written only along the corridor that is read.
  grid_ = std::make_shared<HeightGrid>(HeightGrid::zeros_shaped_like(field));
  grid_->clear_summary();
  tile_columns_ = (field.columns() + tile_nodes - 1) / tile_nodes;
  tile_rows_ = (field.rows() + tile_nodes - 1) / tile_nodes;
  tiles_per_m_ = 1.0 / (double(tile_nodes) * field.spacing_m());
  const std::size_t tiles = tile_columns_ * tile_rows_;
  ready_ = tiles ? std::make_unique<std::atomic<std::uint8_t>[]>(tiles) : nullptr;
  around_ready_ = tiles ? std::make_unique<std::atomic<std::uint8_t>[]>(tiles) : nullptr;
  for (std::size_t t = 0; t < tiles; ++t) {
    ready_[t].store(0, std::memory_order_relaxed);
    around_ready_[t].store(0, std::memory_order_relaxed);
  }
  block_known_.assign(grid_->summary_columns() * grid_->summary_rows(), 0);
  ready_count_ = 0;
  all_ready_.store(tiles == 0, std::memory_order_release);
}

void LazyDilatedGrid::forget(const HeightGrid& field, const MapBounds& box,
                             std::shared_ptr<const LazyDilatedGrid> source) {
  source_ = std::move(source);
  forget(field, box);
}

void LazyDilatedGrid::forget(const HeightGrid& field, const MapBounds& box) {
  if (tile_columns_ == 0 || tile_rows_ == 0) return;
  HeightGrid& grid = writable(grid_);
  std::size_t i0, i1, j0, j1;
  field.node_range(dilator_.reach(box), i0, i1, j0, j1);
  std::size_t ti0, ti1, tj0, tj1;
  tile_span(i0, i1, tile_columns_, ti0, ti1);
  tile_span(j0, j1, tile_rows_, tj0, tj1);
  for (std::size_t tj = tj0; tj <= tj1; ++tj) {
    for (std::size_t ti = ti0; ti <= ti1; ++ti) {
      std::atomic<std::uint8_t>& r = ready_[tj * tile_columns_ + ti];
      if (r.load(std::memory_order_relaxed)) --ready_count_;
      r.store(0, std::memory_order_relaxed);
    }
  }
  for (std::size_t tj = tj0 ? tj0 - 1 : 0; tj <= std::min(tj1 + 1, tile_rows_ - 1); ++tj) {
    for (std::size_t ti = ti0 ? ti0 - 1 : 0; ti <= std::min(ti1 + 1, tile_columns_ - 1); ++ti) {
      around_ready_[tj * tile_columns_ + ti].store(0, std::memory_order_relaxed);
    }
  }
  // Every block holding a node of those tiles loses its summary.
  std::size_t bi0, bi1, bj0, bj1;
  block_span(ti0 * tile_nodes, last_node_of_tile(ti1, grid.columns()), grid.summary_columns(), bi0, bi1);
  block_span(tj0 * tile_nodes, last_node_of_tile(tj1, grid.rows()), grid.summary_rows(), bj0, bj1);
  for (std::size_t bj = bj0; bj <= bj1; ++bj) {
    for (std::size_t bi = bi0; bi <= bi1; ++bi) {
      block_known_[bj * grid.summary_columns() + bi] = 0;
      grid.forget_summary_block(bi, bj);
    }
  }
  all_ready_.store(false, std::memory_order_release);
}

void LazyDilatedGrid::tile_span(std::size_t n0, std::size_t n1, std::size_t tiles, std::size_t& t0,
                                std::size_t& t1) noexcept {
  t0 = std::min(n0 / tile_nodes, tiles - 1);
  t1 = std::min(n1 / tile_nodes, tiles - 1);
}

const HeightGrid& LazyDilatedGrid::over_tiles(const HeightGrid& field, const MapBounds& box) const {
  // The summary blocks over the box reach a block past it, the bilinear a cell; a cell
  // more covers the rounding of the multiply (a tile too many is only work).
  constexpr double guard = double(block + 3) / double(tile_nodes);
  if (tile_columns_ == 0 || tile_rows_ == 0) return nodes();  // never reset: nothing to read
  // Outside the grid the queries read the edge nodes: a box beyond the far edge must still
  // reach back from it (the last tile may hold a single node column), so it is clamped
  // into the grid first (NaN stays NaN).
  const MapBounds& b = grid_->bounds();
  auto in_x = [&](double x) { return x < b.x_min_m ? b.x_min_m : (x > b.x_max_m ? b.x_max_m : x); };
  auto in_y = [&](double y) { return y < b.y_min_m ? b.y_min_m : (y > b.y_max_m ? b.y_max_m : y); };
  const double fx0 = (in_x(box.x_min_m) - b.x_min_m) * tiles_per_m_ - guard;
  const double fx1 = (in_x(box.x_max_m) - b.x_min_m) * tiles_per_m_ + guard;
  const double fy0 = (in_y(box.y_min_m) - b.y_min_m) * tiles_per_m_ - guard;
  const double fy1 = (in_y(box.y_max_m) - b.y_min_m) * tiles_per_m_ + guard;
  // NaN reads no definite place, so it may read anywhere.
  if (!(fx0 <= fx1 && fy0 <= fy1)) return everywhere(field);
  const std::size_t ti0 = tile_of(fx0, tile_columns_), ti1 = tile_of(fx1, tile_columns_);
  const std::size_t tj0 = tile_of(fy0, tile_rows_), tj1 = tile_of(fy1, tile_rows_);
  for (std::size_t tj = tj0; tj <= tj1; ++tj) {
    for (std::size_t ti = ti0; ti <= ti1; ++ti) {
      if (!ready(ti, tj)) {
        fill(field, ti0, ti1, tj0, tj1);
        return *grid_;
      }
    }
  }
  return *grid_;
}

const HeightGrid& LazyDilatedGrid::over_piece(const HeightGrid& field, const PathPiece& piece) const {
  const MapBounds box = piece.horizontal_bounds();
  if (piece.is_arc() || !too_wide_to_fill(box)) return over_tiles(field, box);
  // The cells a line crosses lie in the boxes of its stretches of at most a tile each way;
  // over_tiles' guard covers the rounding of where the walk puts them.
  const Vec2 a = piece.from, d = piece.to - piece.from;
  // A non-finite piece has no stretches to walk (the step count would be UB): its box.
  if (!std::isfinite(d.x()) || !std::isfinite(d.y())) return over_tiles(field, box);
  const double tile_m = 1.0 / tiles_per_m_;
  const auto steps = static_cast<std::size_t>(std::ceil(std::max(std::abs(d.x()), std::abs(d.y())) / tile_m));
  Vec2 p = a;
  for (std::size_t k = 1; k <= steps; ++k) {
    const Vec2 q = k == steps ? piece.to : Vec2(a + d * (double(k) / double(steps)));
    (void)over_tiles(field, MapBounds{std::min(p.x(), q.x()), std::max(p.x(), q.x()), std::min(p.y(), q.y()),
                                      std::max(p.y(), q.y())});
    p = q;
  }
  return *grid_;
}

void LazyDilatedGrid::update_around(std::size_t ti, std::size_t tj) const noexcept {
  bool all = true;
  for (std::size_t nj = tj ? tj - 1 : 0; nj <= std::min(tj + 1, tile_rows_ - 1) && all; ++nj)
    for (std::size_t ni = ti ? ti - 1 : 0; ni <= std::min(ti + 1, tile_columns_ - 1); ++ni)
      all = all && ready_[nj * tile_columns_ + ni].load(std::memory_order_relaxed) != 0;
  around_ready_[tj * tile_columns_ + ti].store(all ? 1 : 0, std::memory_order_release);
}

const HeightGrid& LazyDilatedGrid::everywhere(const HeightGrid& field) const {
  if (tile_columns_ == 0 || tile_rows_ == 0) return nodes();
  if (!all_ready_.load(std::memory_order_acquire)) fill(field, 0, tile_columns_ - 1, 0, tile_rows_ - 1);
  return *grid_;
}

std::size_t LazyDilatedGrid::tiles_filled() const {
  const std::lock_guard guard(lock_);
  return ready_count_;
}

const HeightGrid& LazyDilatedGrid::field_of_tiles(const HeightGrid& field, std::size_t ti0, std::size_t ti1,
                                                  std::size_t tj0, std::size_t tj1) const {
  if (!source_) return field;
  // Only the tiles still to fill need the source (a query's range is mostly ready).
  std::size_t a0 = ti1 + 1, a1 = 0, b0 = tj1 + 1, b1 = 0;
  for (std::size_t tj = tj0; tj <= tj1; ++tj) {
    for (std::size_t ti = ti0; ti <= ti1; ++ti) {
      if (ready(ti, tj)) continue;
      a0 = std::min(a0, ti), a1 = std::max(a1, ti), b0 = std::min(b0, tj), b1 = std::max(b1, tj);
    }
  }
  if (a0 > a1) return field;  // nothing to dilate
  const std::size_t last_i = last_node_of_tile(a1, field.columns()), last_j = last_node_of_tile(b1, field.rows());
  const MapBounds nodes{field.node_x_m(a0 * tile_nodes), field.node_x_m(last_i), field.node_y_m(b0 * tile_nodes),
                        field.node_y_m(last_j)};
  // The stencil reads the corners of the cells it crosses, up to two cells past the reach
  // of its polygon.
  return source_->over(field, reach(nodes).grown(2.0 * field.spacing_m()));
}

void LazyDilatedGrid::fill(const HeightGrid& shape_or_field, std::size_t ti0, std::size_t ti1, std::size_t tj0,
                           std::size_t tj1) const {
  const std::lock_guard guard(lock_);
  HeightGrid& grid = *grid_;  // not shared: not dilated everywhere
  const std::size_t tiles = tile_columns_ * tile_rows_;
  if (ready_count_ == 0 && ti0 == 0 && tj0 == 0 && ti1 + 1 == tile_columns_ && tj1 + 1 == tile_rows_) {
    fill_whole(source_ ? source_->everywhere(shape_or_field) : shape_or_field);
    return;
  }
  const HeightGrid& field = field_of_tiles(shape_or_field, ti0, ti1, tj0, tj1);
  std::vector<std::size_t> filled;                 // published only once their blocks are summarised
  std::vector<std::uint8_t> filled_now(tiles, 0);  // so that done() is a lookup, not a search
  for (std::size_t tj = tj0; tj <= tj1; ++tj) {
    for (std::size_t ti = ti0; ti <= ti1; ++ti) {
      if (ready_[tj * tile_columns_ + ti].load(std::memory_order_relaxed)) continue;
      const std::size_t i0 = ti * tile_nodes, i1 = last_node_of_tile(ti, grid.columns());
      const std::size_t j0 = tj * tile_nodes, j1 = last_node_of_tile(tj, grid.rows());
      if (filler_) {
        filler_->fill(i0, i1, j0, j1, grid);
      } else {
        dilator_.dilate(field, i0, i1, j0, j1, grid);
      }
      filled.push_back(tj * tile_columns_ + ti);
      filled_now[tj * tile_columns_ + ti] = 1;
    }
  }
  if (filled.empty()) return;
  auto done = [&](std::size_t ti, std::size_t tj) {
    const std::size_t t = tj * tile_columns_ + ti;
    return filled_now[t] != 0 || ready_[t].load(std::memory_order_relaxed) != 0;
  };
  // A block is summarised once all the tiles holding its nodes are filled: those of a
  // filled tile, and the last row and column of blocks of the tiles before it.
  const std::size_t bc = grid.summary_columns(), br = grid.summary_rows();
  for (const std::size_t t : filled) {
    const std::size_t ti = t % tile_columns_, tj = t / tile_columns_;
    std::size_t bi0, bi1, bj0, bj1;
    block_span(ti * tile_nodes, last_node_of_tile(ti, grid.columns()), bc, bi0, bi1);
    block_span(tj * tile_nodes, last_node_of_tile(tj, grid.rows()), br, bj0, bj1);
    for (std::size_t bj = bj0; bj <= bj1; ++bj) {
      for (std::size_t bi = bi0; bi <= bi1; ++bi) {
        if (block_known_[bj * bc + bi]) continue;
        std::size_t ci0, ci1, cj0, cj1;
        tile_span(bi * block, std::min((bi + 1) * block, grid.columns() - 1), tile_columns_, ci0, ci1);
        tile_span(bj * block, std::min((bj + 1) * block, grid.rows() - 1), tile_rows_, cj0, cj1);
        if (!done(ci0, cj0) || !done(ci1, cj0) || !done(ci0, cj1) || !done(ci1, cj1)) continue;
        grid.refresh_summary_block(bi, bj);
        block_known_[bj * bc + bi] = 1;
      }
    }
  }
  for (const std::size_t t : filled) ready_[t].store(1, std::memory_order_release);
  for (const std::size_t t : filled) {
    const std::size_t ti = t % tile_columns_, tj = t / tile_columns_;
    for (std::size_t nj = tj ? tj - 1 : 0; nj <= std::min(tj + 1, tile_rows_ - 1); ++nj)
      for (std::size_t ni = ti ? ti - 1 : 0; ni <= std::min(ti + 1, tile_columns_ - 1); ++ni) update_around(ni, nj);
  }
  ready_count_ += filled.size();
  if (ready_count_ == tiles) all_ready_.store(true, std::memory_order_release);
}

void LazyDilatedGrid::fill_whole(const HeightGrid& field) const {
  // Nothing is ready, so no reader looks at any node or block: the grid is dilated in one
  // pass as dilate_height_grid does (one window for a wide stencil, not one per tile).
  HeightGrid& grid = *grid_;  // not shared: not dilated everywhere
  if (filler_) {
    filler_->fill(0, grid.columns() - 1, 0, grid.rows() - 1, grid);
  } else {
    dilator_.dilate(field, 0, grid.columns() - 1, 0, grid.rows() - 1, grid);
  }
  grid.rebuild_summary();
  std::fill(block_known_.begin(), block_known_.end(), std::uint8_t{1});
  const std::size_t tiles = tile_columns_ * tile_rows_;
  for (std::size_t t = 0; t < tiles; ++t) ready_[t].store(1, std::memory_order_release);
  for (std::size_t t = 0; t < tiles; ++t) around_ready_[t].store(1, std::memory_order_release);
  ready_count_ = tiles;
  all_ready_.store(true, std::memory_order_release);
}

}  // namespace uavplan
