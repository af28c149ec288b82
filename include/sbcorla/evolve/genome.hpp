#pragma once
/// @file genome.hpp
/// @brief An EL individual: the set of connections it contains, as a bitset over a
/// GenomeSpace, and the genetic operators of Algorithm 3 (initialisation, Figure 4.1's
/// crossover, single-connection mutation, delete_alternate_ways).

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

/// @brief A set of connection ids of one GenomeSpace.
class Genome {
 public:
  Genome() = default;
  explicit Genome(std::size_t connections) : words_((connections + 63) / 64, 0), size_(connections) {}

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool has(std::uint32_t c) const { return (words_[c >> 6] >> (c & 63)) & 1u; }
  void set(std::uint32_t c) { words_[c >> 6] |= std::uint64_t{1} << (c & 63); }
  void reset(std::uint32_t c) { words_[c >> 6] &= ~(std::uint64_t{1} << (c & 63)); }
  void assign(std::uint32_t c, bool on) { on ? set(c) : reset(c); }
  void flip(std::uint32_t c) { words_[c >> 6] ^= std::uint64_t{1} << (c & 63); }
  /// @brief Number of connections present (the individual's complexity as is).
  [[nodiscard]] std::size_t count() const;
  /// @brief The k-th present connection in id order (k < count()).
  [[nodiscard]] std::uint32_t nth(std::size_t k) const;
  /// @brief Present connection ids in ascending order.
  [[nodiscard]] std::vector<std::uint32_t> ids() const;
  /// @brief Calls f(id) for every present connection, ascending.
  template <class F>
  void forEach(F&& f) const {
    for (std::size_t w = 0; w < words_.size(); ++w)
      for (std::uint64_t bits = words_[w]; bits; bits &= bits - 1)
        f(static_cast<std::uint32_t>(w * 64 + static_cast<unsigned>(__builtin_ctzll(bits))));
  }
  /// @brief Calls f(id) for every present connection in [first, last), ascending.
  template <class F>
  void forEachIn(std::uint32_t first, std::uint32_t last, F&& f) const {
    if (first >= last) return;
    const std::size_t lastWord = (last - 1) >> 6;
    for (std::size_t w = first >> 6; w <= lastWord; ++w) {
      std::uint64_t bits = words_[w] & rangeMask(w, first, last);
      for (; bits; bits &= bits - 1)
        f(static_cast<std::uint32_t>(w * 64 + static_cast<unsigned>(__builtin_ctzll(bits))));
    }
  }
  /// @brief Connections [first, first + count) as bits, the first lowest (count in [1, 64],
  /// first + count <= size()).
  [[nodiscard]] std::uint64_t bits(std::uint32_t first, unsigned count) const {
    const std::size_t w = first >> 6;
    const unsigned shift = first & 63;
    std::uint64_t v = words_[w] >> shift;
    if (shift != 0 && shift + count > 64) v |= words_[w + 1] << (64 - shift);
    return count == 64 ? v : v & ((std::uint64_t{1} << count) - 1);
  }
  /// @brief Makes connections [first, last) present exactly where they are in `source`
  /// (a genome of the same size).
  void assignRange(const Genome& source, std::uint32_t first, std::uint32_t last);
  /// @brief A hash of the present connections: equal genomes hash equal.
  [[nodiscard]] std::uint64_t hash() const;
  friend bool operator==(const Genome&, const Genome&) = default;

  /// @brief The bits as stored, connection c at bit c mod 64 of word c / 64 (for sending a
  /// genome to another process, island_codec.hpp).
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }
  /// @brief The genome of `connections` connections whose bits are `words` (as words()
  /// gives them); std::invalid_argument when their number does not fit or a bit past the
  /// last connection is set.
  static Genome fromWords(std::size_t connections, std::vector<std::uint64_t> words);

 private:
  /// The bits of word w that lie in [first, last), which must overlap it.
  static std::uint64_t rangeMask(std::size_t w, std::uint32_t first, std::uint32_t last) {
    const std::size_t lo = w * 64;
    std::uint64_t mask = ~std::uint64_t{0};
    if (first > lo) mask &= ~std::uint64_t{0} << (first - lo);
    if (last < lo + 64) mask &= ~(~std::uint64_t{0} << (last - lo));
    return mask;
  }
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

/// @brief Algorithm 3, step 2: every local and goal connection present with probability
/// `connectRate` (κ), every link with probability `csConnectRate` (ρ). `stop`, when given,
/// is polled every few thousand connections (at ten thousand robots one genome takes
/// seconds); once it says yes the genome is returned unfinished.
Genome randomGenome(const GenomeSpace& space, double connectRate, double csConnectRate, Rng& rng,
                    const std::function<bool()>& stop = {});

/// @brief Figure 4.1's crossover at connection `point` (S_i -> S_j) of `first`: the
/// connection itself and every connection leaving S_j or a node downstream of S_j in
/// `first` are exchanged between the two parents; connections elsewhere stay.
/// Returns the children (first', second').
std::pair<Genome, Genome> crossover(const GenomeSpace& space, const Genome& first, const Genome& second,
                                    std::uint32_t point);

/// @brief Crossover at a uniformly chosen connection of `first`; copies when it has none.
std::pair<Genome, Genome> crossover(const GenomeSpace& space, const Genome& first, const Genome& second, Rng& rng);

/// @brief Single-point mutation: adds or deletes one connection chosen uniformly among
/// all possible ones. Returns its id.
std::uint32_t mutate(const GenomeSpace& space, Genome& genome, Rng& rng);

/// @brief delete_alternate_ways (Appendix A.3): wherever several present connections
/// feed the same input of a node (or the same goal type), keeps one at random and
/// deletes the others. Returns the number deleted.
std::size_t deleteAlternateWays(const GenomeSpace& space, Genome& genome, Rng& rng);

}  // namespace sbcorla
