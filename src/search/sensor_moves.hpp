#pragma once
/// @file sensor_moves.hpp
/// @brief The neighbours of a sensor set in the sensor search, one at a time: drops first
/// (they save a sensor outright), then swaps within a kind, then adds, each group in a
/// seeded random order.
///
/// A neighbour is made only when it is asked for: at thousands of robots a set has tens of
/// thousands of units and the swaps number units x units, far more than memory holds as
/// sets (2,500 robots of A: 10^7 swaps of 7,500 bytes each), while the search tries a few.

#include <cstdint>
#include <optional>
#include <vector>

#include "sbcorla/util/random.hpp"

namespace sbcorla::detail {

/// @brief Neighbours of `on` (one char per unit, 1 when on) where unit u is of kind
/// kinds[u]; a swap turns an on unit off and an off unit of its kind on.
class SensorMoves {
 public:
  /// Swaps up to this many are listed and shuffled as one group; beyond it each on unit's
  /// swaps are shuffled when it is reached (the units themselves in a random order).
  static constexpr std::size_t kListedSwaps = std::size_t{1} << 20;

  SensorMoves(const std::vector<char>& on, const std::vector<std::uint32_t>& kinds, Rng& rng);

  /// @brief The next neighbour, or nullopt when all have been given.
  std::optional<std::vector<char>> next();

 private:
  struct Move {
    std::uint32_t off;  ///< unit switched (flipped)
    std::uint32_t on;   ///< second unit switched on (a swap), or kNone
  };
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<char> apply(const Move& m) const;
  /// Refills swaps_ with the next on unit's swaps (lazy mode); false when none is left.
  bool nextSwapUnit();

  const std::vector<char>& on_;
  const std::vector<std::uint32_t>& kinds_;
  Rng& rng_;
  std::vector<Move> drops_, swaps_, adds_;
  std::vector<std::uint32_t> swapUnits_;  // lazy mode: on units whose swaps are still to come
  bool lazy_ = false;
  int group_ = 0;
  std::size_t at_ = 0;
};

}  // namespace sbcorla::detail
