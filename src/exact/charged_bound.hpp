#pragma once
// A lower bound on the cost of every solution that serves every robot, without the flows
// (for teams whose flows are too many to enumerate, application B from 10 robots).
//
// Each instance is charged to one robot: a relational instance (one with an `about`) that
// is not a receive to the robot it is about, every other instance to its owner; each
// sensor to its owner. In a solution, robot j's goal needs a derivation (the instances
// upstream of its goal edges); what of it is charged to j, with j's sensors it uses, is at
// least the cheapest such derivation, where instances charged to others cost nothing.
// Charges are disjoint, so these minima add up to a bound. The minimum is relaxed (no
// acyclicity, MSS or MTH) and found by CBC, one small model per robot.

#include <cstdint>
#include <optional>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

struct ChargedBound {
  double cost = 0;               ///< the sum over robots (a bound on complete solutions)
  std::vector<double> perRobot;  ///< each robot's minimum, or CBC's bound on it
  bool complete = true;          ///< false when `stop` fired before every robot's model
  /// Why the candidates were not all listed (the bound is then 0): cancelled or time, or
  /// memory pressure (the structure gave up before the search had to stop).
  std::optional<StopReason> stoppedBy;
};

/// Infinite (per robot and in all) when some robot cannot be served at all.
ChargedBound chargedCostLowerBound(const Problem& problem, const Termination* stop = nullptr);

/// The candidate instances chargedCostLowerBound lists before any model, at least: one per
/// schema of each robot, and n - 1 (one about each teammate) per relational one. They grow
/// as n^2 (A at 10,000 robots: about 4e8), so the caller can tell beforehand what fits.
std::uint64_t chargedCandidateCount(const Team& team);

/// Bytes of memory a candidate instance takes with its needs (measured: docs/scale.md).
inline constexpr std::uint64_t kChargedBytesPerCandidate = 160;

}  // namespace sbcorla::detail
