#pragma once
// A flat hash map for EL's pruning memo (private to src/evolve).

#include <algorithm>
#include <cstdint>
#include <vector>

namespace sbcorla::detail {

/// Open-addressing map from 64-bit keys to values, cleared in O(1) by a stamp: the pruner's
/// memo is rebuilt for every individual, so it must not allocate per entry. It stops growing
/// once it holds `maxEntries` (so it holds fewer than twice that: 64 MB of slots for EL's
/// memo by default, where B-1000 grew it to 1.5 GB); then put() forgets new keys (a memo
/// may: the value is computed again) and still updates the keys it holds.
template <class Value>
class FlatMemo {
 public:
  explicit FlatMemo(std::size_t maxEntries = std::size_t{1} << 19) : maxEntries_(maxEntries) {}
  const Value* find(std::uint64_t key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.stamp != stamp_) return nullptr;
      if (s.key == key) return &s.value;
    }
  }
  void put(std::uint64_t key, const Value& value) {
    const bool full = (size_ + 1) * 2 > slots_.size() && size_ >= maxEntries_;
    if (!full && (size_ + 1) * 2 > slots_.size()) grow();
    if (slots_.empty()) return;
    for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.stamp != stamp_) {
        if (full) return;  // a known key is still updated
        s = {key, stamp_, value};
        ++size_;
        return;
      }
      if (s.key == key) {
        s.value = value;
        return;
      }
    }
  }
  void clear() {
    size_ = 0;
    if (++stamp_ == 0) {  // wrapped: really clear
      for (Slot& s : slots_) s.stamp = 0;
      stamp_ = 1;
    }
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t stamp = 0;
    Value value;
  };
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    const std::uint32_t oldStamp = stamp_;
    slots_.assign(std::max<std::size_t>(1024, old.size() * 2), Slot{});
    mask_ = slots_.size() - 1;
    stamp_ = 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.stamp == oldStamp) put(s.key, s.value);
  }
  std::vector<Slot> slots_;
  std::size_t maxEntries_;
  std::size_t mask_ = 0, size_ = 0;
  std::uint32_t stamp_ = 1;
};

}  // namespace sbcorla::detail
