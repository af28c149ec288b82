#pragma once
// Traces part of a valid solution backwards into a robot-independent chunk graph: what a
// first-level chunk (harvest.cpp) and a coalition template (coalition.cpp) are made of.
// Roles are numbered by first appearance; a node's feeders are visited in its schema's input
// order, so the graph does not depend on node ids or edge order.

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sbcorla/chunks/harvest.hpp"

namespace sbcorla {

class ChunkGraphTracer {
 public:
  using Feeders = std::vector<std::vector<std::pair<std::uint32_t, TypeId>>>;  ///< per node: (from, type)

  /// Traces into `graph` (owned by the caller), which reset() leaves to the caller to clear.
  ChunkGraphTracer(const Team& team, const TeamSolution& solution, const Feeders& feeders, FirstLevelChunk& graph,
                   std::string what)
      : team_(team), sol_(solution), feeders_(feeders), graph_(graph), what_(std::move(what)) {}

  void reset() {
    roleOf_.clear();
    robotOf_.clear();
    index_.clear();
  }

  ChunkRole roleFor(RobotId r) {
    if (auto it = roleOf_.find(r); it != roleOf_.end()) return it->second;
    if (roleOf_.size() >= kChunkNoRole) throw std::invalid_argument(what_ + " involves too many robots");
    const auto role = static_cast<ChunkRole>(roleOf_.size());
    roleOf_.emplace(r, role);
    robotOf_.push_back(r);
    graph_.robotTypes.push_back(team_.robot(r).type);
    return role;
  }

  [[nodiscard]] bool hasRole(RobotId r) const { return roleOf_.count(r) != 0; }
  [[nodiscard]] const std::vector<RobotId>& robotsByRole() const { return robotOf_; }
  /// The solution nodes visited since reset(), ascending.
  [[nodiscard]] std::vector<std::uint32_t> visitedNodes() const {
    std::vector<std::uint32_t> out;
    for (const auto& [node, idx] : index_) out.push_back(node);
    return out;
  }

  /// The graph node of solution node `v`, adding it and what feeds it (preorder).
  std::uint16_t visit(std::uint32_t v) {
    if (auto it = index_.find(v); it != index_.end()) return it->second;
    const SchemaInstance& n = sol_.nodes[v];
    ChunkNode c;
    c.schema = team_.schema(n.schema).name;
    c.role = n.role;
    c.robot = roleFor(n.robot);
    if (n.about != kNoId) c.about = roleFor(n.about);
    const auto idx = static_cast<std::uint16_t>(graph_.nodes.size());
    graph_.nodes.push_back(c);
    index_.emplace(v, idx);
    const auto& feeds = feeders_[v];
    if (n.role == Role::Receive) {
      const auto& [from, info] = feeds.front();  // exactly one link (valid solution)
      graph_.edges.push_back({visit(from), idx, team_.infoType(info).name});
      return idx;
    }
    for (TypeId in : team_.inputsOf(n.schema, n.role)) {
      const auto f = std::find_if(feeds.begin(), feeds.end(), [&](const auto& e) { return e.second == in; });
      graph_.edges.push_back({visit(f->first), idx, team_.infoType(in).name});
    }
    return idx;
  }

  /// Adds to the graph its cost (schemas, and each sensor once per role) and the fingerprint
  /// of the schemas' definitions.
  void finish() {
    std::set<std::pair<ChunkRole, SensorId>> sensors;
    std::set<SchemaId> used;
    for (const auto& [node, idx] : index_) {
      const Schema& s = team_.schema(sol_.nodes[node].schema);
      graph_.cost += s.cost;
      used.insert(sol_.nodes[node].schema);
      for (SensorId x : s.sensors) sensors.insert({graph_.nodes[idx].robot, x});
    }
    for (const auto& [role, x] : sensors) graph_.cost += team_.sensor(x).cost;
    graph_.fingerprint = definitionFingerprint(team_, std::vector<SchemaId>(used.begin(), used.end()));
  }

 private:
  const Team& team_;
  const TeamSolution& sol_;
  const Feeders& feeders_;
  FirstLevelChunk& graph_;
  std::string what_;
  std::map<RobotId, ChunkRole> roleOf_;
  std::vector<RobotId> robotOf_;
  std::map<std::uint32_t, std::uint16_t> index_;
};

}  // namespace sbcorla
