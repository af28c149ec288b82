#include "sbcorla/evolve/selection.hpp"

#include <algorithm>
#include <stdexcept>

namespace sbcorla {

Selector::Selector(std::span<const double> fitness, bool proportionate, double tournamentRate)
    : fitness_(fitness), proportionate_(proportionate), rate_(tournamentRate) {
  if (fitness.empty()) throw std::invalid_argument("selection needs at least one individual");
  if (proportionate_) {
    cumulative_.reserve(fitness.size());
    double sum = 0;
    for (double f : fitness) {
      if (!(f >= 0)) throw std::invalid_argument("fitness-proportionate selection needs fitness >= 0");
      sum += f;
      cumulative_.push_back(sum);
    }
  }
}

std::size_t Selector::pick(Rng& rng) const {
  const std::size_t n = fitness_.size();
  if (proportionate_) {
    const double total = cumulative_.back();
    if (total <= 0) return rng.below(n);
    const double x = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), x);
    return std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), n - 1);
  }
  const std::size_t a = rng.below(n);
  const std::size_t b = rng.below(n);
  const bool aFitter = fitness_[a] > fitness_[b] || (fitness_[a] == fitness_[b] && a <= b);
  const bool fitterWins = rng.chance(rate_);
  return aFitter == fitterWins ? a : b;
}

std::vector<std::size_t> Selector::pick(std::size_t count, Rng& rng) const {
  std::vector<std::size_t> out(count);
  for (auto& i : out) i = pick(rng);
  return out;
}

}  // namespace sbcorla
