#include "sensor_moves.hpp"

#include <algorithm>
#include <unordered_map>

namespace sbcorla::detail {

SensorMoves::SensorMoves(const std::vector<char>& on, const std::vector<std::uint32_t>& kinds, Rng& rng)
    : on_(on), kinds_(kinds), rng_(rng) {
  const auto units = static_cast<std::uint32_t>(on.size());
  std::unordered_map<std::uint32_t, std::size_t> offOfKind;
  for (std::uint32_t u = 0; u < units; ++u)
    if (!on[u]) ++offOfKind[kinds[u]];
  std::size_t swaps = 0;
  for (std::uint32_t u = 0; u < units; ++u)
    if (on[u])
      if (const auto it = offOfKind.find(kinds[u]); it != offOfKind.end()) swaps += it->second;
  lazy_ = swaps > kListedSwaps;
  for (std::uint32_t u = 0; u < units; ++u) {
    if (!on[u]) {
      adds_.push_back({u, kNone});
      continue;
    }
    drops_.push_back({u, kNone});
    if (lazy_) {
      swapUnits_.push_back(u);
      continue;
    }
    for (std::uint32_t v = 0; v < units; ++v)
      if (!on[v] && kinds[v] == kinds[u]) swaps_.push_back({u, v});
  }
  // The same draws, in the same order, as when every neighbour was a set of its own.
  rng_.shuffle(drops_);
  if (lazy_)
    rng_.shuffle(swapUnits_);
  else
    rng_.shuffle(swaps_);
  rng_.shuffle(adds_);
  if (lazy_) std::reverse(swapUnits_.begin(), swapUnits_.end());  // taken from the back
}

std::vector<char> SensorMoves::apply(const Move& m) const {
  std::vector<char> next = on_;
  next[m.off] = static_cast<char>(!on_[m.off]);
  if (m.on != kNone) next[m.on] = 1;
  return next;
}

bool SensorMoves::nextSwapUnit() {
  swaps_.clear();
  at_ = 0;
  while (swaps_.empty() && !swapUnits_.empty()) {
    const std::uint32_t u = swapUnits_.back();
    swapUnits_.pop_back();
    for (std::uint32_t v = 0; v < on_.size(); ++v)
      if (!on_[v] && kinds_[v] == kinds_[u]) swaps_.push_back({u, v});
    rng_.shuffle(swaps_);
  }
  return !swaps_.empty();
}

std::optional<std::vector<char>> SensorMoves::next() {
  while (group_ <= 2) {
    const std::vector<Move>& group = group_ == 0 ? drops_ : (group_ == 1 ? swaps_ : adds_);
    if (at_ < group.size()) return apply(group[at_++]);
    if (group_ == 1 && lazy_ && nextSwapUnit()) continue;
    ++group_;
    at_ = 0;
  }
  return std::nullopt;
}

}  // namespace sbcorla::detail
