#pragma once
// Per-genome lower bounds of EL's pruning (private to src/evolve).

#include <algorithm>
#include <cstdint>
#include <stdexcept>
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
      : space_(space), tables_(tables), entries_(space.nodeCount() * tables.budgets(), {kInf, 0}) {
    // Each input's feeds: incoming() runs by type, so one slice of it per input.
    slotBegin_.push_back(0);
    for (std::uint32_t node = 0; node < space.nodeCount(); ++node) {
      const auto in = space.incoming(node);
      if (space.node(node).role != Role::Receive)
        for (TypeId type : tables.inputsOf(node)) {
          Slice slice{in.size(), in.size()};
          for (std::size_t i = 0; i < in.size(); ++i)
            if (space.connection(in[i]).type == type) {
              slice.first = std::min(slice.first, i);
              slice.last = i + 1;
            }
          if (slice.first == in.size()) slice.last = slice.first;
          for (std::size_t i = slice.first; i < slice.last; ++i)
            if (space.connection(in[i]).type != type) throw std::logic_error("GenomeBounds: incoming() not by type");
          slices_.push_back(slice);
        }
      slotBegin_.push_back(static_cast<std::uint32_t>(slices_.size()));
    }
  }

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
      for (std::uint32_t k = slotBegin_[node]; k < slotBegin_[node + 1] && total < kInf; ++k) {
        double best = kInf;
        for (std::size_t i = slices_[k].first; i < slices_[k].last; ++i)
          if (genome_->has(in[i])) best = std::min(best, tables_.feedBound(in[i], budget));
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
  struct Slice {  // positions in a node's incoming() of one input's feeds
    std::size_t first, last;
  };
  const GenomeSpace& space_;
  const PruningTables& tables_;
  const Genome* genome_ = nullptr;
  std::vector<Entry> entries_;
  std::vector<Slice> slices_;
  std::vector<std::uint32_t> slotBegin_;  // node n's inputs are slices_[slotBegin_[n], slotBegin_[n + 1])
  std::uint32_t stamp_ = 0;
};

}  // namespace sbcorla::detail
