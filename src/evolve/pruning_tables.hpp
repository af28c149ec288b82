#pragma once
// What EL's pruning precomputes per genome space (private to src/evolve).

#include <cstdint>
#include <span>
#include <vector>

#include "eval_memo.hpp"
#include "pruning_state.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla::detail {

/// Per-node facts the pruner asks for millions of times per generation, looked up once:
/// lower bounds, the item a state produces, dense memo indices, inputs and subjects (the
/// team's own accessors check their arguments on every call).
class PruningTables {
 public:
  PruningTables(const GenomeSpace& space, TeamLimits limits);

  /// Cheapest derivation of the node with every connection present and subjects ignored,
  /// with `budget` links: a lower bound for any individual, used to skip feeds that cannot win.
  [[nodiscard]] double lowerBound(std::uint32_t node, std::uint8_t budget) const {
    return bound_[std::min<std::size_t>(budget, bound_.size() - 1)][node];
  }

  /// What feeding a consumer through local connection `c` costs at least: the source's
  /// bound, or, where the consumer produces its robot's own information, the source's
  /// bound without that information (a `ps3` feeding `ps4` needs the position `ps4` makes).
  [[nodiscard]] double feedBound(std::uint32_t c, std::uint8_t budget) const {
    return feedBound_[std::min<std::size_t>(budget, feedBound_.size() - 1)][c];
  }
  [[nodiscard]] std::size_t budgets() const { return budgets_; }

  /// A lower bound for the state itself, at least lowerBound(node, budget): where the
  /// partner decides which feeds are possible (a teammate's own information comes only
  /// from that teammate's send), those feeds' bounds, two levels down. Only for states
  /// with a dense index; the others get the node's bound.
  [[nodiscard]] double lowerBound(const State& s) const {
    const std::size_t i = stateIndex(s);
    return i == EvalMemo::kNoIndex ? lowerBound(s.node, s.budget) : stateBound_[i];
  }

  /// A lower bound for the state derived for its consumer, whose item is then being
  /// derived: at least lowerBound(s). A send to a receive that makes the receiver's own
  /// information (A's `cs_other`) may not start from that information: relaying the
  /// receiver's own position back to it is never a derivation of it.
  [[nodiscard]] double lowerBoundForConsumer(const State& s) const {
    const std::size_t i = stateIndex(s);
    if (i == EvalMemo::kNoIndex) return lowerBound(s.node, s.budget);
    const std::size_t base = consumerBase_[s.node];
    return base == EvalMemo::kNoIndex ? stateBound_[i] : consumerBound_[base + (i - stateBase_[s.node])];
  }

  /// The information a state produces: its robot, output type and subject; what a send
  /// node transmits is a separate item from what its robot holds.
  [[nodiscard]] std::uint64_t itemOf(const State& s) const {
    const RobotId subject = itemAboutPartner_[s.node] ? s.partner : robot_[s.node];
    return ((itemBase_[s.node] + subject) << 1) | itemSend_[s.node];
  }

  /// Dense memo indices: per node, (budget, partner code) for states, so that a node's
  /// partners, visited in turn, are adjacent; (input, budget) for demands. kNoIndex where
  /// there is none (the keyed map answers): a team too large for a dense state table,
  /// budgets beyond MSS - 1, inputs beyond the 8 bits demandKey keeps.
  [[nodiscard]] std::size_t stateIndex(const State& s) const {
    const std::size_t code = s.partner == kNoId ? 0 : std::size_t{s.partner} + 1;
    if (code >= partnerCodes_[s.node] || s.budget >= budgets_) return EvalMemo::kNoIndex;
    return stateBase_[s.node] + std::size_t{s.budget} * partnerCodes_[s.node] + code;
  }
  [[nodiscard]] std::size_t demandIndex(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) const {
    if (slot > 0xFF || budget >= budgets_) return EvalMemo::kNoIndex;
    return demandBase_[consumer] + slot * budgets_ + budget;
  }
  [[nodiscard]] std::size_t stateSlots() const { return stateSlots_; }
  [[nodiscard]] std::size_t demandSlots() const { return demandBase_.back(); }

  [[nodiscard]] bool isOther(TypeId type) const { return otherType_[type] != 0; }
  [[nodiscard]] std::span<const TypeId> inputsOf(std::uint32_t node) const { return inputs_[node]; }

 private:
  void computeBounds(const GenomeSpace& space, TeamLimits limits);
  [[nodiscard]] double relaxed(const GenomeSpace& space, std::uint32_t node, const std::vector<double>& values,
                               const std::vector<double>* below) const;
  [[nodiscard]] std::vector<double> ownItemBounds(const GenomeSpace& space, const std::vector<double>* below,
                                                  std::vector<double>& restrictedFeed) const;
  /// An item (robot, type of its own information) no derivation may use: none is kNoId.
  struct Forbidden {
    RobotId robot = kNoId;
    TypeId type = kNoId;
  };
  [[nodiscard]] double stateBound(const GenomeSpace& space, const State& s, int depth, Forbidden forbidden) const;

  std::vector<std::vector<double>> bound_;      // [budget][node]
  std::vector<std::vector<double>> feedBound_;  // [budget][local connection]
  std::vector<RobotId> robot_;
  std::vector<std::uint64_t> itemBase_;  // (robot * types + type) * robots
  std::vector<std::uint8_t> itemSend_, itemAboutPartner_;
  std::size_t budgets_ = 1;
  std::vector<std::size_t> stateBase_, demandBase_;
  std::vector<std::uint32_t> partnerCodes_;  // 1 + robots for a relational node, else 1
  std::size_t stateSlots_ = 0;
  std::vector<double> stateBound_;         // per dense state index
  std::vector<std::size_t> consumerBase_;  // per node: where its bounds for the consumer start, or kNoIndex
  std::vector<double> consumerBound_;
  std::vector<std::span<const TypeId>> inputs_;
  std::vector<std::uint8_t> otherType_;
};

}  // namespace sbcorla::detail
