#pragma once
/// @file team_solution.hpp
/// @brief The graph of a team solution (spec section 3): schema instances, goal nodes
/// and the edges that carry information between them.

#include <cstdint>
#include <string>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/schema.hpp"

namespace sbcorla {

class Team;

/// @brief One running copy of a schema on a robot. `about` is the partner robot of a
/// relational instance and kNoId otherwise.
struct SchemaInstance {
  RobotId robot = kNoId;
  SchemaId schema = kNoId;
  Role role = Role::None;
  RobotId about = kNoId;

  friend bool operator==(const SchemaInstance&, const SchemaInstance&) = default;
};

/// @brief An edge end: a schema instance (by index) or the goal node of a robot.
struct NodeRef {
  enum class Kind : std::uint8_t { Instance, Goal };
  Kind kind = Kind::Instance;
  std::uint32_t index = kNoId;  ///< instance index, or robot id for a goal

  static NodeRef instance(std::uint32_t i) { return {Kind::Instance, i}; }
  static NodeRef goal(RobotId robot) { return {Kind::Goal, robot}; }
  [[nodiscard]] bool isGoal() const { return kind == Kind::Goal; }
  friend bool operator==(const NodeRef&, const NodeRef&) = default;
};

/// @brief A directed edge carrying one information type.
struct SolutionEdge {
  NodeRef from;
  NodeRef to;
  TypeId info = kNoId;
  friend bool operator==(const SolutionEdge&, const SolutionEdge&) = default;
};

/// @brief A team solution. The empty solution (no nodes, no edges) is valid and serves no
/// robot. `labels` optionally names the nodes (ids read from a file); when empty, nodes
/// are called n0, n1, ...
struct TeamSolution {
  std::vector<SchemaInstance> nodes;
  std::vector<SolutionEdge> edges;
  std::vector<std::string> labels;

  /// @brief Appends an instance and returns its index.
  std::uint32_t add(const SchemaInstance& node);
  void connect(NodeRef from, NodeRef to, TypeId info) { edges.push_back({from, to, info}); }

  [[nodiscard]] bool empty() const { return nodes.empty() && edges.empty(); }
  /// @brief Display name: the node's label (or n<i>), or goal:<robot id>.
  [[nodiscard]] std::string name(const Team& team, NodeRef ref) const;
  /// @brief Name plus (robot schema role about) for messages.
  [[nodiscard]] std::string describe(const Team& team, std::uint32_t node) const;
};

}  // namespace sbcorla
