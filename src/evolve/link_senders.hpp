#pragma once
// Which robots link into each robot in a genome, as bit rows (private to src/evolve).

#include <cstdint>
#include <span>
#include <vector>

#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"

namespace sbcorla::detail {

/// For a genome, the robots with a present link into each robot: read once per genome by
/// the pruning, which takes a relational node's free partner from them. A genome holds
/// n(n - 1) links per channel, so they are read by words: each sender's links become a row
/// of the sender-by-receiver matrix, which is transposed in 64 x 64 blocks.
class LinkSenders {
 public:
  explicit LinkSenders(const GenomeSpace& space);

  /// @brief Reads `genome`'s links (a genome of the space given at construction).
  void read(const Genome& genome);

  /// @brief Robot r's senders: bit j of word j / 64 is set when robot j links into r.
  [[nodiscard]] std::span<const std::uint64_t> of(RobotId r) const {
    return {senders_.data() + std::size_t{r} * words_, words_};
  }
  [[nodiscard]] std::size_t words() const { return words_; }

 private:
  struct Run {  // one send node's links: consecutive ids, receivers ascending
    std::uint32_t first, last;
    RobotId from;
    bool dense;  // to every other robot: the k-th to robot k, or k + 1 from `from` on
  };
  void orBits(std::uint64_t* row, std::uint32_t at, const Genome& genome, std::uint32_t first,
              std::uint32_t count) const;

  const GenomeSpace& space_;
  std::size_t robots_ = 0, words_ = 0, blocks_ = 0;
  std::vector<Run> runs_;
  std::vector<RobotId> linkTo_;                     // per link: the receiving robot
  std::vector<std::uint64_t> receivers_, senders_;  // [robot][word], rows padded to whole blocks
};

}  // namespace sbcorla::detail
