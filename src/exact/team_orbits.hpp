#pragma once
// Orbits of interchangeable robots (the same sensors, hence the same schemas) and the small
// team on which a charged bound for one robot may be computed instead of the whole team.
//
// Why the small team is enough: in a valid solution, the goal of a served robot j is
// reached from nodes of at most MSS robots (its owners, j included). Renaming robots of one
// orbit into one another keeps every schema, cost and rule, so j's derivation can be
// renamed onto j, at most MSS - 1 other robots of each orbit, and one stand-in robot for
// every robot its relational nodes are about without owning a node there (such a robot's
// sensors do not matter, only that it is another robot). What the derivation charges j is
// unchanged, so the cheapest derivation in the small team is at most j's charge in the
// solution. Orbits that cannot reach j through MSS - 1 links (no communication schema in
// common along the way) are left out: no owner of j's derivation comes from them.

#include <cstdint>
#include <vector>

#include "sbcorla/model/task.hpp"

namespace sbcorla::detail {

/// Robots grouped by sensor set, in order of first appearance.
struct RobotOrbits {
  std::vector<std::uint32_t> of;              ///< the orbit of each robot
  std::vector<std::vector<RobotId>> members;  ///< each orbit's robots, ascending
  /// The orbits sharing a communication schema with each orbit (a link is possible).
  std::vector<std::vector<std::uint32_t>> linked;
};

/// @brief The orbits of a team's robots.
RobotOrbits robotOrbits(const Team& team);

/// A team standing in for the whole one in robot j's charged bound (see above).
struct ReducedTeam {
  Problem problem;
  RobotId robot = kNoId;          ///< j, in `problem`
  std::vector<RobotId> original;  ///< the original robot each robot of `problem` is (kNoId: the stand-in)
};

/// @brief The reduced team of robot `j`.
ReducedTeam reducedTeamFor(const Problem& problem, const RobotOrbits& orbits, RobotId j);

}  // namespace sbcorla::detail
