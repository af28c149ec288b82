#pragma once
// A Lagrangian bound on a binary Milp: every row is relaxed with a multiplier except the
// convexity rows (at most one of their columns), and the multipliers are improved by
// projected subgradient steps (Polyak's rule towards a known solution's objective). Any
// non-negative multipliers give a valid bound, so the best one met is kept, with the
// reduced costs at it: a column whose reduced cost alone lifts the bound above the known
// objective is in no better solution (reduced-cost fixing).

#include <limits>
#include <vector>

#include "milp.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

struct LagrangianOptions {
  /// Rows `sum x <= 1` kept in the subproblem; their columns must be disjoint.
  std::vector<int> convexityRows;
  /// Columns fixed at 1 (the rest range over {0, 1}).
  std::vector<char> fixedOne;
  /// The objective of a known solution (with the fixed columns at 1): the steps' target.
  double upperBound = 0;
  int maxIterations = 5000;
  /// The iterations stop once the bound reaches it (e.g. when that proves the known solution).
  double stopAt = std::numeric_limits<double>::infinity();
  /// Starting multipliers by row (empty: 0); negative ones and those of kept rows are ignored.
  std::vector<double> initial;
  const Termination* stop = nullptr;
};

struct LagrangianResult {
  double bound = 0;    ///< best bound met (the objective with the fixed columns at 1)
  bool found = false;  ///< false when no iteration ran
  int iterations = 0;
  /// At the best multipliers: for each column, how much setting it to 1 (instead of the
  /// subproblem's choice) raises the bound at least (0 for columns the subproblem takes).
  std::vector<double> penalty;
  /// The running average of the subproblem's choices by column: an approximate LP solution.
  std::vector<double> primal;
};

/// Rows with a finite lower bound are left out (a relaxation of them is still a bound).
LagrangianResult lagrangianBound(const Milp& milp, const LagrangianOptions& options);

}  // namespace sbcorla::detail
