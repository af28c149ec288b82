#pragma once
/// @file selection.hpp
/// @brief EL's two selection methods (`-v`): fitness-proportionate (roulette wheel) and
/// tournament between two individuals, the fitter winning with probability `-w`.

#include <cstddef>
#include <span>
#include <vector>

#include "sbcorla/util/random.hpp"

namespace sbcorla {

/// @brief Picks indices into a fixed list of fitness values (all >= 0).
class Selector {
 public:
  /// @brief `proportionate`: roulette wheel (uniform when every fitness is 0);
  /// otherwise tournament of two with `tournamentRate`.
  Selector(std::span<const double> fitness, bool proportionate, double tournamentRate);
  /// @brief One index.
  std::size_t pick(Rng& rng) const;
  /// @brief `count` independent picks.
  std::vector<std::size_t> pick(std::size_t count, Rng& rng) const;

 private:
  std::span<const double> fitness_;
  bool proportionate_;
  double rate_;
  std::vector<double> cumulative_;
};

}  // namespace sbcorla
