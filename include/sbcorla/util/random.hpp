#pragma once
/// @file random.hpp
/// @brief A seeded random generator whose streams are identical on every platform and
/// standard library (std:: distributions are not), so seeds reproduce results anywhere.

#include <cstdint>
#include <utility>
#include <vector>

namespace sbcorla {

/// @brief xoshiro256** seeded through splitmix64.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  /// @brief Next raw 64-bit value.
  std::uint64_t next();
  /// @brief Uniform integer in [0, n), unbiased; n must be > 0.
  std::uint64_t below(std::uint64_t n);
  /// @brief Uniform integer in [lo, hi] (inclusive).
  std::int64_t between(std::int64_t lo, std::int64_t hi);
  /// @brief Uniform real in [0, 1) with 53 random bits.
  double uniform();
  /// @brief True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// @brief An independent generator derived from this one's seed and `stream`
  /// (for per-thread or per-item streams that do not depend on scheduling).
  [[nodiscard]] Rng split(std::uint64_t stream) const;

  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
};

}  // namespace sbcorla
