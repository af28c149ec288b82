#pragma once
/// @file potential_solution.hpp
/// @brief CA's first step (Algorithm 1, steps 1-2): every minimal way for one robot to
/// obtain the task's types, with the inputs other robots must send it.
///
/// A potential solution is robot-independent. Its nodes run on the served robot (role 0,
/// "self"); relational nodes name their partner by role (1.. are other robots, "helpers");
/// each receive node carries a *demand*: helper `sender` must send the channel's `send`
/// type about `subject`. How a helper produces what it sends is decided when the
/// potential solution is assigned to real robots (see assignment.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "sbcorla/model/roles.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

struct PotentialSolution {
  struct Node {
    SchemaId schema = kNoId;
    Role role = Role::None;
    RoleIndex about = kNoRole;  ///< partner role of a relational node
  };
  struct Edge {
    std::uint16_t from, to;  ///< node indices (local edge)
    TypeId info;
  };
  struct Goal {
    std::uint16_t node;
    TypeId info;
  };
  struct Demand {
    std::uint16_t receiveNode;
    RoleIndex sender;   ///< who sends (a helper role)
    RoleIndex subject;  ///< whom the sent information is about
  };
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  std::vector<Goal> goals;
  std::vector<Demand> demands;
  RoleIndex roles = 1;                 ///< self plus helper roles used
  double localCost = 0;                ///< the served robot's nodes and their sensors
  double estimatedCost = 0;            ///< localCost plus a lower bound of what helpers spend
  std::vector<SchemaId> localSchemas;  ///< sorted, distinct: what the served robot must have

  /// @brief One line in the notation of the dissertation's Figure 3.3, with roles:
  /// "ps4(about h1) & ps5(about h1) & cs_own<-[h1 sends f1 about h1]".
  [[nodiscard]] std::string describe(const Team& team) const;
};

/// @brief The largest bound on a robot's own nodes per potential solution (node indexes
/// within one are 16-bit).
inline constexpr int kMaxLocalNodes = 1000;

struct PotentialOptions {
  int maxLocalNodes = 8;  ///< bound on the served robot's nodes per potential solution
  std::size_t maxSolutions = 100000;
};

/// @brief All potential solutions over the team's schemas (as if one robot had them all),
/// within MSS (at most max_subteam - 1 helper roles), sorted by estimated cost.
std::vector<PotentialSolution> enumeratePotentialSolutions(const Problem& problem,
                                                           const PotentialOptions& options = {});

/// @brief Indices of the potential solutions a robot can run (its schemas cover the local
/// part), in the order of `all` (Algorithm 1, step 2).
std::vector<std::uint32_t> potentialSolutionsFor(const Team& team, RobotId robot,
                                                 const std::vector<PotentialSolution>& all);

/// @brief potentialSolutionsFor every robot, found through an index: each potential
/// solution is looked up from the local schema fewest robots have, so a team where every
/// robot has schemas of its own (application C) is not n robots times n potential solutions.
std::vector<std::vector<std::uint32_t>> potentialSolutionsByRobot(const Team& team,
                                                                  const std::vector<PotentialSolution>& all);

}  // namespace sbcorla
