#pragma once
// What the derivation of one robot's goals charges that robot at least: one small MILP
// over the charge candidates (charge_candidates.hpp), see charged_bound.hpp for how these
// minima add up to a bound.

#include <span>
#include <vector>

#include "charge_candidates.hpp"

namespace sbcorla::detail {

/// How the cost of each instance is charged to one robot. Any such rule gives a bound, as
/// long as every cost is charged at most once in all; which is strongest depends on the
/// application (on A, `outputSubject` charges the partner's position that a robot derives
/// its own from to that robot; on B the partner rule charges a teammate's status it reads).
struct ChargeRule {
  /// Each instance to the subject of its output (the robot its output is about); else the
  /// partner rule: a relational instance, but a receive, to the robot it is about, every
  /// other instance to its owner.
  bool outputSubject = false;
  /// A send that is not relational is charged 1/MTH of its cost on each of its links, to
  /// the receiving robot, and not to its owner: it has at most MTH receivers.
  bool splitSends = false;
};

/// The least charge of robot j's derivation.
struct RobotMinimum {
  double value = 0;  ///< a lower bound on it (the minimum when `proven`; +inf: j cannot be served)
  bool proven = false;
  std::vector<RobotId> senders;  ///< the robots with a link into j in the minimising derivation
  int cycleCuts = 0;             ///< rows added to forbid derivations that support themselves
};

/// The least charge to robot `j` of a derivation of its goals in which every node's inputs
/// are produced before it (no cycle), what is charged to other robots free, j's sensors paid
/// once, and each robot s with a link into j costing `linkPrice[s]` (empty: no prices).
/// Valid when stopped at any point (the value is then a weaker bound, at least 0).
RobotMinimum chargedRobotMinimum(const Problem& problem, const ChargeCandidates& candidates, RobotId j,
                                 const ChargeRule& rule, std::span<const double> linkPrice, bool acyclic,
                                 const Termination* stop);

}  // namespace sbcorla::detail
