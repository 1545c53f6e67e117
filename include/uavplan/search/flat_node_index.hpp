#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace uavplan {

/// The search core's duplicate detection for problems with sparse keys: key -> node id,
/// open addressing with linear probing over one array. std::unordered_map allocated a node
/// per state and chased a pointer per lookup (docs/performance.md, "The search's tables").
/// clear() resets only the slots used, so a warm index costs nothing to reuse; the table
/// doubles when half full.
template <class Key, class Hash>
class FlatNodeIndex {
 public:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  /// The node id stored for key, or none.
  std::uint32_t find(const Key& key) const noexcept {
    if (slots_.empty()) return none;
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.id == none) return none;
      if (s.key == key) return s.id;
    }
  }
  /// Stores id for a key not yet present (id != none).
  void insert(const Key& key, std::uint32_t id) {
    if (2 * (used_.size() + 1) > slots_.size()) grow();
    place(key, id);
  }
  void clear() noexcept {
    for (const std::size_t slot : used_) slots_[slot].id = none;
    used_.clear();
  }

 private:
  struct Slot {
    Key key{};
    std::uint32_t id = none;  ///< none: empty (any key value may be a real key)
  };

  std::size_t slot_of(const Key& key) const noexcept { return static_cast<std::size_t>(Hash{}(key)) & mask_; }
  void place(const Key& key, std::uint32_t id) {
    std::size_t i = slot_of(key);
    while (slots_[i].id != none) i = (i + 1) & mask_;
    slots_[i] = Slot{key, id};
    used_.push_back(i);
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    std::vector<std::size_t> old_used;
    old_used.swap(used_);
    const std::size_t n = old.empty() ? std::size_t{1} << 12 : 2 * old.size();
    slots_.assign(n, Slot{});
    mask_ = n - 1;
    used_.reserve(old_used.size() * 2);
    for (const std::size_t slot : old_used) place(old[slot].key, old[slot].id);
  }

  std::vector<Slot> slots_;
  std::vector<std::size_t> used_;
  std::size_t mask_ = 0;
};

}  // namespace uavplan
