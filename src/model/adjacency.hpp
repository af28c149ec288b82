#pragma once
// Compressed rows of a graph's arcs, shared by the validator and the solution figures (not
// installed).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace sbcorla::detail {

/// Lists of neighbours in one array (compressed rows): a graph of n nodes costs three
/// allocations, not n.
class Adjacency {
 public:
  /// Row a of arc (a, b) gets b; with `reversed`, row b gets a. Rows keep the arcs' order.
  void build(std::uint32_t rows, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& arcs, bool reversed) {
    start_.assign(rows + 1, 0);
    for (const auto& [a, b] : arcs) ++start_[(reversed ? b : a) + 1];
    for (std::uint32_t r = 0; r < rows; ++r) start_[r + 1] += start_[r];
    items_.resize(arcs.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (const auto& [a, b] : arcs) items_[fill[reversed ? b : a]++] = reversed ? a : b;
  }
  [[nodiscard]] std::span<const std::uint32_t> operator[](std::uint32_t row) const {
    return {items_.data() + start_[row], items_.data() + start_[row + 1]};
  }

 private:
  std::vector<std::uint32_t> start_, items_;
};

}  // namespace sbcorla::detail
