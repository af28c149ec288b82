#pragma once
// Per-genome lower bounds of EL's pruning (private to src/evolve).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "pruning_tables.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"

namespace sbcorla::detail {

/// Each (node, budget)'s bound with one genome's present feeds one level down, in place of
/// every possible one, worked out when first asked: a node lacking every useful feed of
/// an input is skipped with all its partners at once. At least the tables' node bound.
class GenomeBounds {
 public:
  GenomeBounds(const GenomeSpace& space, const PruningTables& tables)
      : space_(space), tables_(tables), entries_(space.nodeCount() * tables.budgets(), {kInf, 0}) {}

  /// @brief Forgets the last genome's bounds; `genome` must outlive the next calls.
  void begin(const Genome& genome) {
    genome_ = &genome;
    if (++stamp_ == 0) {  // wrapped: really forget
      for (Entry& e : entries_) e.stamp = 0;
      stamp_ = 1;
    }
  }

  [[nodiscard]] double operator()(std::uint32_t node, std::uint8_t budget) {
    const std::size_t b = std::min<std::size_t>(budget, tables_.budgets() - 1);
    Entry& e = entries_[std::size_t{node} * tables_.budgets() + b];
    if (e.stamp == stamp_) return e.value;
    double total = space_.standaloneCost(node);
    if (space_.node(node).role == Role::Receive) {
      total = 0;  // its links: the state's own bound and the link feeds look at them
    } else {
      const auto in = space_.incoming(node);
      for (TypeId type : tables_.inputsOf(node)) {
        double best = kInf;
        for (std::uint32_t c : in)
          if (space_.connection(c).type == type && genome_->has(c)) best = std::min(best, tables_.feedBound(c, budget));
        total += best;
      }
    }
    e = {std::max(total, tables_.lowerBound(node, budget)), stamp_};
    return e.value;
  }

 private:
  struct Entry {
    double value;
    std::uint32_t stamp;  // the genome's stamp when value was worked out
  };
  const GenomeSpace& space_;
  const PruningTables& tables_;
  const Genome* genome_ = nullptr;
  std::vector<Entry> entries_;
  std::uint32_t stamp_ = 0;
};

}  // namespace sbcorla::detail
