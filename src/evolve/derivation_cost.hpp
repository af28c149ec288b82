#pragma once
// The cost of deriving an item in EL's pruning, with the cycle cuts it depends on and the
// items its cheapest derivation uses (private to src/evolve).

#include <array>
#include <cstdint>

namespace sbcorla::detail {

/// A small set of items; more than K makes it overflow (and its owner uncacheable).
template <std::size_t K>
struct ItemSet {
  std::array<std::uint64_t, K> items{};
  std::uint8_t count = 0;
  bool overflow = false;
  void add(std::uint64_t item) {
    for (std::uint8_t i = 0; i < count; ++i)
      if (items[i] == item) return;
    if (count == K)
      overflow = true;
    else
      items[count++] = item;
  }
  void merge(const ItemSet& o) {
    overflow = overflow || o.overflow;
    for (std::uint8_t i = 0; i < o.count; ++i) add(o.items[i]);
  }
  void remove(std::uint64_t item) {
    for (std::uint8_t i = 0; i < count; ++i)
      if (items[i] == item) {
        items[i] = items[--count];
        return;
      }
  }
  void clear() {
    count = 0;
    overflow = false;
  }
  [[nodiscard]] bool empty() const { return count == 0 && !overflow; }
};

/// Items in progress that a derivation ran into (it was cut there to avoid deriving an
/// item from itself).
constexpr std::size_t kMaxDeps = 4;
using Deps = ItemSet<kMaxDeps>;

/// The items the cheapest derivation found uses, its own included.
constexpr std::size_t kMaxSupport = 8;
using Support = ItemSet<kMaxSupport>;

/// A derivation cost, the cuts it relies on and what its cheapest derivation uses. It is
/// the cost wherever every cut item is being derived too and no used item is: the
/// derivation is allowed there, and nothing cheaper was cut away. Elsewhere it is
/// derived again.
struct Eval {
  double cost = 0;
  Deps deps;
  Support support;
};

}  // namespace sbcorla::detail
