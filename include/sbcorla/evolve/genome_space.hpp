#pragma once
/// @file genome_space.hpp
/// @brief The graph every EL individual lives in (Appendix A.1): one node per robot and
/// available schema (communication schemas as a send and a receive node), one goal node
/// per robot, and every connection an individual may contain.
///
/// The node count is linear in the team: a relational schema gets one node per robot,
/// not one per partner; partners are decided when an individual is pruned (see
/// pruning.hpp and docs/evolve.md).

#include <cstdint>
#include <span>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/schema.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

/// @brief A node of the genome graph: a schema on a robot (in a role), or a goal node
/// (`schema == kNoId`).
struct GenomeNode {
  RobotId robot = kNoId;
  SchemaId schema = kNoId;
  Role role = Role::None;
  [[nodiscard]] bool isGoal() const { return schema == kNoId; }
};

/// @brief Where a connection runs: within a robot, from a send node to another robot's
/// receive node, or into a goal node.
enum class ConnectionKind : std::uint8_t { Local, Link, Goal };

/// @brief A possible connection `from -> to` carrying `type`.
struct Connection {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  TypeId type = kNoId;
  ConnectionKind kind = ConnectionKind::Local;
};

/// @brief All nodes and possible connections of a problem. Connection ids are dense and
/// in a fixed order, so a genome is a bitset over them. The space keeps a reference to
/// the problem, which must outlive it.
class GenomeSpace {
 public:
  explicit GenomeSpace(const Problem& problem);

  [[nodiscard]] const Problem& problem() const { return *problem_; }
  /// @brief Instance nodes followed by one goal node per robot (SUM_SCHEMA).
  [[nodiscard]] std::size_t nodeCount() const { return nodes_.size(); }
  /// @brief Schema nodes only, without goal nodes (the count `-f` prints).
  [[nodiscard]] std::size_t schemaNodeCount() const { return goalBase_; }
  [[nodiscard]] const GenomeNode& node(std::uint32_t id) const { return nodes_[id]; }
  [[nodiscard]] std::uint32_t goalNode(RobotId robot) const { return goalBase_ + robot; }
  /// @brief The robot's schema nodes: ids [first, last).
  [[nodiscard]] std::pair<std::uint32_t, std::uint32_t> nodesOf(RobotId robot) const {
    return {robotBegin_[robot], robotBegin_[robot + 1]};
  }
  /// @brief The node of (robot, schema, role), or kNoId when the robot lacks the schema.
  [[nodiscard]] std::uint32_t find(RobotId robot, SchemaId schema, Role role) const;

  [[nodiscard]] std::size_t connectionCount() const { return connections_.size(); }
  [[nodiscard]] const Connection& connection(std::uint32_t id) const { return connections_[id]; }
  [[nodiscard]] std::span<const Connection> connections() const { return connections_; }
  /// @brief Connections into `node`, sorted by (type, from).
  [[nodiscard]] std::span<const std::uint32_t> incoming(std::uint32_t node) const;
  /// @brief Connections out of `node`, in id order.
  [[nodiscard]] std::span<const std::uint32_t> outgoing(std::uint32_t node) const;
  /// @brief The connection from -> to, or kNoId.
  [[nodiscard]] std::uint32_t findConnection(std::uint32_t from, std::uint32_t to) const;

  /// @brief Local or goal connections of robot r come first (ids below linkBegin());
  /// links follow.
  [[nodiscard]] std::uint32_t linkBegin() const { return linkBegin_; }
  [[nodiscard]] std::size_t linkCount() const { return connections_.size() - linkBegin_; }

  /// @brief The output type of a schema node (kNoId for send and goal nodes).
  [[nodiscard]] TypeId outputOf(std::uint32_t node) const;
  /// @brief The inputs of a node: schema inputs, the send type, the task's required
  /// types for a goal node; a receive node's single input (the link) is its receive
  /// schema's send type.
  [[nodiscard]] std::span<const TypeId> inputsOf(std::uint32_t node) const;
  /// @brief Whether an instance of this node needs a partner robot.
  [[nodiscard]] bool isRelational(std::uint32_t node) const { return relational_[node] != 0; }
  /// @brief Schema cost plus the costs of its sensors (an upper bound on what the node adds).
  [[nodiscard]] double standaloneCost(std::uint32_t node) const { return standaloneCost_[node]; }

 private:
  const Problem* problem_;
  std::vector<GenomeNode> nodes_;
  std::vector<std::uint32_t> robotBegin_;
  std::uint32_t goalBase_ = 0;
  std::vector<Connection> connections_;
  std::uint32_t linkBegin_ = 0;
  std::vector<std::uint32_t> inBegin_, inIds_, outBegin_, outIds_;
  std::vector<std::uint8_t> relational_;
  std::vector<double> standaloneCost_;
  std::vector<std::vector<TypeId>> receiveInputs_;  ///< per channel schema: {send type}
};

}  // namespace sbcorla
