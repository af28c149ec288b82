#pragma once
// A primal heuristic: the MILP over a few flows per demand, those the Lagrangian bound
// prices best (the least reduced cost), is small enough for CBC to solve in a fraction of
// the time the whole model would need, and its optimum is often the whole model's.

#include <cstddef>
#include <functional>
#include <vector>

#include "flow_model.hpp"

namespace sbcorla::detail {

/// The flow set with `perDemand` times as many flows as there are demands: those of least
/// reduced cost over all demands (the sum of `penalty`, by column of `model` built on
/// `flows`, over the columns the flow forces to 1), and each demand's best. Instances and
/// placed nodes are kept; `complete` tells whether every flow was kept. `stop`, when given,
/// is asked between robots (ranking D-100's 83,121 flows takes a quarter of a second): once
/// it says stop, the set returned is cut short and of no use.
FlowSet restrictFlows(const FlowSet& flows, const FlowModel& model, const std::vector<double>& penalty,
                      std::size_t perDemand, const Termination* stop = nullptr);

struct RestrictedRuns {
  bool improved = false;             ///< some restricted model beat the incumbent
  int models = 0;                    ///< restricted models solved or started
  std::size_t largestPerDemand = 0;  ///< flows per demand in the last one
  bool wholeSolved = false;          ///< the last held every flow and was solved to optimality
};

/// Solves restricted models with `perDemand`, then twice, four times... as many flows per
/// demand (and the incumbent's flows) with CBC, each below the incumbent's objective and
/// within half the time left (at most 2 s and four times the previous model's time), until
/// `stop` fires, a model is not solved to optimality within its time, a model holds every
/// flow, or the next would hold more than `mostFlows` of them. Each solution found goes to
/// `offer` (which returns whether it was better).
RestrictedRuns solveRestricted(const Problem& problem, const FlowSet& flows, const FlowModel& model,
                               const std::vector<double>& penalty, std::size_t perDemand, TeamSolution incumbent,
                               const Termination& stop, const std::function<bool(const TeamSolution&)>& offer,
                               double mostFlows = 0.1);

}  // namespace sbcorla::detail
