#pragma once
// A primal heuristic on the flows: one flow per demand, demands in the order an
// approximate LP solution (the Lagrangian bound's averaged choices) trusts their best
// flows, each taking the most trusted, or the cheapest at the margin, of its flows
// compatible with those chosen before. Compatible flows make a valid solution together
// (see flow_model.hpp): one placed node per instance, MTH per sender, MSS per robot.

#include <vector>

#include "flow_model.hpp"

namespace sbcorla::detail {

enum class Rounding {
  MostTrusted,     ///< each demand takes its most trusted compatible flow
  CheapestMargin,  ///< each demand takes the compatible flow that adds the least cost (ties: most trusted)
};

/// chosen[r][k]: the index of the flow robot r gets for required type k, or -1 (a robot
/// that cannot get every type gets none). `trust` and `tieBreak` are by model column:
/// higher trust first, then lower tieBreak (e.g. the Lagrangian penalties).
std::vector<std::vector<int>> roundFlows(const Problem& problem, const FlowSet& flows, const FlowModel& model,
                                         const std::vector<double>& trust, const std::vector<double>& tieBreak,
                                         Rounding mode = Rounding::MostTrusted);

}  // namespace sbcorla::detail
