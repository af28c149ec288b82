#pragma once
/// @file exact_solver.hpp
/// @brief The exact optimiser: chooses among every flow of every (robot, required type)
/// (flow_enumeration.hpp) with a MILP solved by CBC, and proves the order of solutions
/// (spec section 3) when the enumeration is complete and CBC closes the gap.
///
/// Model: a binary per flow, per placed node (an instance with its feeds) and per
/// (robot, sensor); each (robot, type) takes at most one flow; a robot is assigned when
/// every type has one; a placed node is on when a chosen flow uses it (aggregated per
/// (robot, type)); at most one placed node per instance (exactly-one feeding, hence
/// acyclicity, across flows); sensors paid once per robot; MSS through per-goal robot
/// indicators; MTH through per-pair link indicators. Stage 1 maximises assigned robots
/// and minimises cost at once (a weight above every possible cost); stage 2 maximises the
/// success probability (sum of log-successes) at that cost.

#include <cstdint>
#include <optional>

#include "sbcorla/exact/flow_enumeration.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief Parameters of the exact solver.
struct ExactParams {
  FlowLimits limits;
  double gap = 0;  ///< relative gap at which CBC may stop (0: prove optimality)
  std::optional<TeamSolution> start;  ///< a valid solution to start from (its flows must exist)
  void validate() const;
};

class ExactSolver final : public Solver {
 public:
  explicit ExactSolver(ExactParams params = {});
  [[nodiscard]] std::string_view name() const override { return "exact"; }
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  ExactParams params_;
};

}  // namespace sbcorla
