#pragma once
/// @file flow_enumeration.hpp
/// @brief Every way to deliver one required type to one robot (a *flow*): the
/// upstream-closed set of schema instances, each with exactly one feed per input, that ends
/// in the robot's goal, within MSS. The exact solver chooses among them (flow_model.hpp).
///
/// Instances are placed with their feeds ("placed nodes", hash-consed): two flows that
/// share an instance fed the same way share the placed node, and a solution may contain at
/// most one placed node per instance. No flow derives an item (robot, type, subject) from
/// the same item: some optimal solution never needs that (the inner provider serves every
/// consumer of the outer one at lower cost), so the enumeration stays finite and exact.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

/// @brief An instance with the placed nodes feeding its inputs (in input order; a receive
/// node's single feed is the send node its link comes from).
struct PlacedNode {
  std::uint32_t instance = 0;        ///< index into FlowSet::instances
  std::vector<std::uint32_t> feeds;  ///< placed node ids
};

/// @brief A flow: placed nodes (sorted by instance, one per instance), its root (the node
/// feeding the goal), the robots owning its nodes, and its standalone cost.
struct Flow {
  std::vector<std::uint32_t> placed;  ///< placed node ids, sorted by their instance
  std::uint32_t root = 0;
  std::vector<RobotId> robots;  ///< sorted
  double cost = 0;              ///< its nodes and each (robot, sensor) once
};

/// @brief Bounds on the enumeration; hitting one makes it incomplete (no proof of optimality).
struct FlowLimits {
  std::size_t perDemand = 200000;                ///< flows kept for one (robot, type, subject) demand
  std::size_t total = 1000000;                   ///< placed nodes in all (about 300 bytes each)
  std::uint64_t bytes = std::uint64_t{2} << 30;  ///< the flows and placed nodes kept, in bytes
  /// Above this many robots the enumeration first enumerates `probeRobots` robots and
  /// extrapolates to the team: when the whole would pass a limit, the memory budget or the
  /// time left, it stops there and says why (FlowSet::skipped) instead of starting it.
  std::size_t probeAbove = 1000;
  std::size_t probeRobots = 16;
  std::optional<std::uint64_t> budgetBytes;  ///< memory the enumeration may add (none: no limit)
  bool probeOnly = false;                    ///< stop after the probe (an estimate, no flows kept)
};

/// @brief All flows of a problem.
struct FlowSet {
  std::vector<SchemaInstance> instances;
  std::vector<PlacedNode> placed;
  /// flows[r][k]: the flows delivering required type k (task order) to robot r.
  std::vector<std::vector<std::vector<Flow>>> flows;
  bool complete = true;            ///< false when a limit cut the enumeration
  std::uint64_t combinations = 0;  ///< sub-flow combinations examined
  /// Why the probe found that the whole enumeration would not fit (then it is incomplete
  /// and holds only the probe's flows); empty when it was not probed or fits.
  std::string skipped;
};

/// @brief The robot sending to a receive node: the owner of its single feed.
inline RobotId senderOf(const FlowSet& flows, std::uint32_t receivePlaced) {
  return flows.instances[flows.placed[flows.placed[receivePlaced].feeds.front()].instance].robot;
}

/// @brief Enumerates every flow of `problem` (see the file comment). When `stop` fires,
/// the enumeration ends early and the set is marked incomplete.
FlowSet enumerateFlows(const Problem& problem, const FlowLimits& limits = {}, const Termination* stop = nullptr);

/// @brief Standalone cost of a flow: its instances, and each (robot, sensor) once.
double flowCost(const FlowSet& flows, const Team& team, const Flow& flow);

/// @brief Adds the flows of a valid `solution` (for each goal edge, the instances upstream
/// of it with their feeds) to `flows`, reusing equal ones. Returns, per robot and required
/// type, the index of the solution's flow in `flows.flows[r][k]`, or -1 when it has none.
std::vector<std::vector<int>> addSolutionFlows(FlowSet& flows, const Problem& problem, const TeamSolution& solution);
/// @brief The same for several solutions at once (the flow set's indexes built once): the
/// chosen flows of each, in order.
std::vector<std::vector<std::vector<int>>> addSolutionFlows(FlowSet& flows, const Problem& problem,
                                                            std::span<const TeamSolution> solutions);

}  // namespace sbcorla
