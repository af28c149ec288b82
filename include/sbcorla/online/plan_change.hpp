#pragma once
/// @file plan_change.hpp
/// @brief How one plan differs from the one before it, in terms a team can act on: the
/// robots whose flows changed and the links added and removed. Robots are compared by
/// id, so the two plans may belong to different teams (a robot joined or left).

#include <string>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief A link: `from` sends `info` to `to` (robot ids, type name).
struct PlanLink {
  std::string from, to, info;
  friend auto operator<=>(const PlanLink&, const PlanLink&) = default;
};

/// @brief The difference between two plans.
struct PlanChange {
  std::vector<std::string> robotsChanged;  ///< sorted ids: served before or after, and not the same flow
  std::vector<PlanLink> linksAdded, linksRemoved;
};

/// @brief A robot's flow in a plan: its goal closure as text (instances by robot id,
/// schema, role and partner id, with the edges among them), empty when it has no goal edge.
std::string flowSignature(const Problem& problem, const TeamSolution& plan, RobotId robot);

/// @brief What changed from (`before`, `a`) to (`after`, `b`).
PlanChange planChange(const Problem& before, const TeamSolution& a, const Problem& after, const TeamSolution& b);

}  // namespace sbcorla
