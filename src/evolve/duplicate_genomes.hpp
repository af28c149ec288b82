#pragma once
// Finding individuals whose genome was already evaluated (private to src/evolve).

#include <cstddef>
#include <vector>

#include "sbcorla/evolve/genome.hpp"

namespace sbcorla::detail {

/// Where an individual's evaluation can be copied from.
struct EvaluationSource {
  enum class Kind : unsigned char { Fresh, Current, Previous };
  Kind kind = Kind::Fresh;
  std::size_t index = 0;  ///< into the current or the previous population
};

/// For each genome of `current`: Current j when an earlier individual j of `current` is
/// identical, else Previous k when individual k of `previous` is, else Fresh. Pruning is a
/// function of the genome alone, so copying gives exactly what pruning again would.
std::vector<EvaluationSource> findEvaluated(const std::vector<Genome>& current, const std::vector<Genome>& previous);

}  // namespace sbcorla::detail
