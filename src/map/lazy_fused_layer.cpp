#include "uavplan/map/lazy_fused_layer.hpp"

#include <algorithm>
#include <span>

#include "uavplan/map/tile_filler.hpp"

namespace uavplan {

void LazyFusedLayer::Sources::sum_threats(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1,
                                          std::vector<double>& sum, std::vector<unsigned char>& written) const {
  const std::size_t width = i1 - i0 + 1;
  sum.assign(width * (j1 - j0 + 1), 0.0);  // +0.0, as the eager field starts
  written.assign(sum.size(), 0);
  for (const Recorded& r : threats) {
    const ThreatNodeBounds::Window& w = r.window;
    const std::size_t a0 = std::max(i0, w.i0), a1 = std::min(i1, w.i1);
    const std::size_t b0 = std::max(j0, w.j0), b1 = std::min(j1, w.j1);
    if (a0 > a1 || b0 > b1) continue;
    // A node's bound takes the raises of the window's cells it is a corner of: the nodes
    // one past the tile (inside the window) bring those cells, and a node's value does not
    // depend on the rest of the window (ThreatNodeBounds works a cell at a time).
    const ThreatNodeBounds::Window part{a0 > w.i0 ? a0 - 1 : a0, a1 < w.i1 ? a1 + 1 : a1, b0 > w.j0 ? b0 - 1 : b0,
                                        b1 < w.j1 ? b1 + 1 : b1};
    ThreatNodeBounds values(r.threat, unit_m, *ground, part);
    for (std::size_t j = part.j0; j <= part.j1; ++j) {
      const std::span<const double> row = values.next_row();
      if (j < b0 || j > b1) continue;
      double* out = &sum[(j - j0) * width];
      unsigned char* mark = &written[(j - j0) * width];
      for (std::size_t i = a0; i <= a1; ++i) {
        // Eq. 11 sums the threat fields, in the order they were recorded.
        out[i - i0] += row[i - part.i0];
        mark[i - i0] = 1;
      }
    }
  }
}

class LazyFusedLayer::ThreatFiller final : public TileFiller {
 public:
  explicit ThreatFiller(std::shared_ptr<const Sources> sources) : sources_(std::move(sources)) {}
  void fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const override {
    std::vector<double> sum;
    std::vector<unsigned char> written;
    sources_->sum_threats(i0, i1, j0, j1, sum, written);
    const std::size_t width = i1 - i0 + 1;
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i) out.set_keeping_summary(i, j, sum[(j - j0) * width + (i - i0)]);
  }

 private:
  std::shared_ptr<const Sources> sources_;
};

class LazyFusedLayer::FusedFiller final : public TileFiller {
 public:
  explicit FusedFiller(std::shared_ptr<const Sources> sources) : sources_(std::move(sources)) {}
  void fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const override {
    std::vector<double> sum;
    std::vector<unsigned char> written;
    sources_->sum_threats(i0, i1, j0, j1, sum, written);
    const HeightGrid& shape = sources_->shape();
    const HeightGrid& ground = sources_->ground_over(
        MapBounds{shape.node_x_m(i0), shape.node_x_m(i1), shape.node_y_m(j0), shape.node_y_m(j1)});
    const std::size_t width = i1 - i0 + 1;
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        const std::size_t k = (j - j0) * width + (i - i0);
        // Eq. 12: the maximum with the ground, taken (in this order, for a NaN's sake) where
        // a threat was written; a node no threat reaches keeps the ground.
        out.set_keeping_summary(i, j, written[k] ? std::max(ground.at(i, j), sum[k]) : ground.at(i, j));
      }
    }
  }

 private:
  std::shared_ptr<const Sources> sources_;
};

LazyFusedLayer::LazyFusedLayer(std::shared_ptr<const HeightGrid> ground, double horizontal_unit_m,
                               std::vector<Recorded> threats, std::shared_ptr<const LazyDilatedGrid> lazy_ground) {
  auto sources = std::make_shared<Sources>();
  sources->ground = std::move(ground);
  sources->lazy_ground = std::move(lazy_ground);
  sources->unit_m = horizontal_unit_m;
  sources->threats = std::move(threats);
  sources_ = sources;
  if (!sources_->threats.empty()) {
    fused_ = std::make_shared<LazyDilatedGrid>();
    fused_->reset(std::make_shared<const FusedFiller>(sources_), sources_->shape());
  }
}

const LazyDilatedGrid& LazyFusedLayer::threat_grid() const {
  std::call_once(threat_made_, [this] {
    auto grid = std::make_unique<LazyDilatedGrid>();
    grid->reset(std::make_shared<const ThreatFiller>(sources_), sources_->shape());
    threat_ = std::move(grid);
  });
  return *threat_;
}

std::shared_ptr<const LazyFusedLayer> LazyFusedLayer::with_threat(const Threat& threat,
                                                                  const ThreatNodeBounds::Window& window) const {
  const std::lock_guard guard(next_lock_);
  std::erase_if(next_, [](const auto& entry) { return entry.second.expired(); });
  for (const auto& [known, layer] : next_) {
    if (known == threat) {
      if (auto shared = layer.lock()) return shared;
    }
  }
  std::vector<Recorded> threats = sources_->threats;
  threats.push_back({threat, window});
  auto out = std::make_shared<const LazyFusedLayer>(sources_->ground, sources_->unit_m, std::move(threats),
                                                    sources_->lazy_ground);
  next_.emplace_back(threat, out);
  return out;
}

}  // namespace uavplan
