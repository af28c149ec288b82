#pragma once
/// @file growing_solution.hpp
/// @brief A team solution grown node by node and rolled back on failure, as EL's pruning
/// and ECA's assembler do: instances looked up by a solver-chosen key, the robots upstream
/// of every node (for MSS), the links each robot sends (MTH, HelpLedger), and checkpoints.

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sbcorla/model/help_ledger.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief The sorted union of two sorted robot lists.
inline std::vector<RobotId> robotUnion(std::span<const RobotId> a, std::span<const RobotId> b) {
  std::vector<RobotId> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

template <class Key, class Hash = std::hash<Key>>
class GrowingSolution {
 public:
  struct Checkpoint {
    std::size_t nodes, edges, links;
  };

  void reset(std::size_t robots, int maxHelp) {
    solution_ = {};
    // A solver grows one solution after another of about the same size (EL prunes a
    // population): room for the last one's nodes and edges spares the regrowth.
    solution_.nodes.reserve(lastNodes_);
    solution_.edges.reserve(lastEdges_);
    index_.reserve(lastNodes_);
    keys_.clear();
    upstreamPool_.clear();
    upstreamBegin_.assign(1, 0);
    index_.clear();
    links_.reset(robots, maxHelp);
  }

  /// @brief The node with this key, if it exists.
  [[nodiscard]] std::optional<std::uint32_t> find(const Key& key) const {
    const auto it = index_.find(key);
    return it == index_.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
  }

  /// @brief Adds `instance` under `key`, fed by (node, type) pairs in input order; its
  /// upstream robots are its own and its feeders'.
  std::uint32_t add(const Key& key, const SchemaInstance& instance,
                    std::span<const std::pair<std::uint32_t, TypeId>> fed) {
    const auto index = solution_.add(instance);
    keys_.push_back(key);
    index_.emplace(key, index);
    // The sorted union of its robot and its feeders' upstream robots, at the pool's end.
    const std::size_t first = upstreamPool_.size();
    std::size_t room = first + 1;  // the feeders' lists are read from the pool while it grows
    for (const auto& f : fed) room += upstream(f.first).size();
    if (room > upstreamPool_.capacity()) upstreamPool_.reserve(std::max(room, 2 * upstreamPool_.capacity()));
    upstreamPool_.push_back(instance.robot);
    for (const auto& [from, type] : fed) {
      const std::size_t mid = upstreamPool_.size();
      for (RobotId r : upstream(from))
        if (!std::binary_search(upstreamPool_.begin() + static_cast<std::ptrdiff_t>(first),
                                upstreamPool_.begin() + static_cast<std::ptrdiff_t>(mid), r))
          upstreamPool_.push_back(r);
      std::inplace_merge(upstreamPool_.begin() + static_cast<std::ptrdiff_t>(first),
                         upstreamPool_.begin() + static_cast<std::ptrdiff_t>(mid), upstreamPool_.end());
      solution_.connect(NodeRef::instance(from), NodeRef::instance(index), type);
    }
    upstreamBegin_.push_back(static_cast<std::uint32_t>(upstreamPool_.size()));
    return index;
  }

  void connectGoal(std::uint32_t node, RobotId robot, TypeId type) {
    solution_.connect(NodeRef::instance(node), NodeRef::goal(robot), type);
  }

  [[nodiscard]] Checkpoint mark() const { return {solution_.nodes.size(), solution_.edges.size(), links_.mark()}; }
  void rollback(const Checkpoint& cp) {
    for (std::size_t i = cp.nodes; i < keys_.size(); ++i) index_.erase(keys_[i]);
    solution_.nodes.resize(cp.nodes);
    keys_.resize(cp.nodes);
    upstreamBegin_.resize(cp.nodes + 1);
    upstreamPool_.resize(upstreamBegin_.back());
    solution_.edges.resize(cp.edges);
    links_.rollback(cp.links);
  }

  /// @brief The robots upstream of `node`, itself included, ascending.
  [[nodiscard]] std::span<const RobotId> upstream(std::uint32_t node) const {
    return {upstreamPool_.data() + upstreamBegin_[node], upstreamBegin_[node + 1] - upstreamBegin_[node]};
  }
  [[nodiscard]] const TeamSolution& solution() const { return solution_; }
  /// @brief Hands the solution over and starts empty (links kept until reset()).
  TeamSolution take() {
    lastNodes_ = solution_.nodes.size();
    lastEdges_ = solution_.edges.size();
    TeamSolution s = std::move(solution_);
    solution_ = {};
    keys_.clear();
    upstreamPool_.clear();
    upstreamBegin_.assign(1, 0);
    index_.clear();
    return s;
  }
  HelpLedger& links() { return links_; }
  [[nodiscard]] const HelpLedger& links() const { return links_; }

 private:
  TeamSolution solution_;
  std::vector<Key> keys_;
  std::vector<RobotId> upstreamPool_;            // every node's upstream robots, in node order
  std::vector<std::uint32_t> upstreamBegin_{0};  // node i's are [upstreamBegin_[i], upstreamBegin_[i + 1])
  std::unordered_map<Key, std::uint32_t, Hash> index_;
  HelpLedger links_;
  std::size_t lastNodes_ = 0, lastEdges_ = 0;  // of the solution last taken
};

}  // namespace sbcorla
