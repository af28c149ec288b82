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
///
/// Anytime: a start solution (`ExactParams::start` or `startFile`) is reported at once;
/// once the flows are enumerated, the incumbent source (IncumbentSource, set by whoever
/// runs the solver: the portfolio, or `--algo exact`'s warm starts) is asked for the best
/// solution known, which becomes a start too. The starts' flows join the model and the
/// best start is CBC's cutoff. The enumeration gets at most `enumerationShare` of the
/// time left; the result carries the proven bound (SolveResult::bound) and gap. The solver
/// runs no other search itself.

#include <cstdint>
#include <optional>
#include <string>

#include "sbcorla/exact/flow_enumeration.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of the exact solver.
struct ExactParams {
  FlowLimits limits;
  double gap = 0;                     ///< relative cost gap at which CBC may stop (0: prove optimality)
  double enumerationShare = 0.5;      ///< of the time left, the most the enumeration may take
  std::optional<TeamSolution> start;  ///< a valid solution to start from (e.g. another solver's)
  std::string startFile;              ///< or a solution file (spec section 4) to start from
  /// When the flows are complete and the incumbent serves every robot, a Lagrangian bound
  /// (the volume algorithm) runs first, for at most this share of the time left (0: no);
  /// it bounds the cost where the LP is too slow, and removes the flows it proves useless.
  double lagrangianShare = 0.3;
  std::uint64_t lagrangianIterations = 5000;  ///< its iterations at most
  /// After the Lagrangian bound, CBC solves restricted models (each demand's
  /// `restrictedFlows` flows of least reduced cost, doubled while each is solved) for at
  /// most this share of the time left (0: no), for a better incumbent.
  double restrictedShare = 0.25;
  std::uint64_t restrictedFlows = 4;
  void validate() const;
};

/// @brief The parameter table of the exact solver.
const ParamTable<ExactParams>& exactParamTable();

class ExactSolver final : public Solver {
 public:
  explicit ExactSolver(ExactParams params = {});
  [[nodiscard]] std::string_view name() const override { return "exact"; }
  /// @brief Its model serves a robot only where its closure meets a task's min_success
  /// (docs/exact.md), so its proofs hold under the floor.
  [[nodiscard]] bool provesUnderMinSuccess() const override { return true; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  /// @brief The best solution known elsewhere, asked for once the flows are enumerated
  /// (checked with the validator; an invalid one is ignored).
  void setIncumbentSource(IncumbentSource source) override { incumbent_ = std::move(source); }
  /// @brief Throws std::invalid_argument when the start solution is not valid for `problem`,
  /// InputError when its file cannot be read.
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  /// @brief Above FlowLimits::probeAbove robots: whether the flow enumeration, probed on its
  /// first robots and extrapolated, passes a limit, the memory or the time `budget` leaves.
  [[nodiscard]] std::optional<std::string> cannotFit(const Problem& problem,
                                                     const ResourceBudget& budget) const override;

 private:
  ExactParams params_;
  IncumbentSource incumbent_;
};

/// @brief The exact solver's line on a result: proof, bound, gap, flows and model size.
std::string exactSummary(const SolveResult& result);

/// @brief A lower bound on the cost of any solution that serves every robot: each robot
/// needs, for each required type, its own instance producing it (sensors not counted).
double completeCostLowerBound(const Problem& problem);

}  // namespace sbcorla
