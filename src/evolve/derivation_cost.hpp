#pragma once
// The cost of deriving an item in EL's pruning, with the cycle cuts it depends on
// (private to src/evolve).

#include <array>
#include <cstdint>

namespace sbcorla::detail {

/// Items in progress that a derivation ran into (it was cut there to avoid deriving an
/// item from itself). A result is valid wherever those items are in progress too, and
/// everywhere when there are none. More than kMaxDeps makes it uncacheable.
constexpr std::size_t kMaxDeps = 4;
struct Deps {
  std::array<std::uint64_t, kMaxDeps> items{};
  std::uint8_t count = 0;
  bool overflow = false;
  void add(std::uint64_t item) {
    for (std::uint8_t i = 0; i < count; ++i)
      if (items[i] == item) return;
    if (count == kMaxDeps)
      overflow = true;
    else
      items[count++] = item;
  }
  void merge(const Deps& o) {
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
  [[nodiscard]] bool empty() const { return count == 0 && !overflow; }
};

/// A derivation cost and the cuts it relies on.
struct Eval {
  double cost = 0;
  Deps deps;
};

}  // namespace sbcorla::detail
