#pragma once
/// @file incumbent.hpp
/// @brief Best-so-far bookkeeping that every search shares: the best solution offered in
/// the order of solutions, the times of the first and the best, the improvements, the
/// work done, and the progress reports (each improvement at once, otherwise at most every
/// half second).

#include <cstdint>
#include <optional>

#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief The incumbent of one search run. A solution that serves no robot is never
/// taken: until one serves a robot, the best is the empty solution.
class Incumbent {
 public:
  /// @brief `problem` and `termination` must outlive the incumbent.
  Incumbent(const Problem& problem, const Termination& termination, ProgressFn progress = {});

  /// @brief Takes `solution` when it precedes the best in the order of solutions; reports
  /// it. Returns whether it was taken.
  bool offer(const TeamSolution& solution);
  /// @brief The same with figures already computed. `foundAtSeconds` (when a sub-search
  /// found it earlier than now) is recorded as its time instead of the clock's.
  bool offer(const TeamSolution& solution, const SolutionFigures& figures,
             std::optional<double> foundAtSeconds = std::nullopt);

  /// @brief Counts one unit of work and, at most every half second, reports progress.
  void tick();
  /// @brief Sets the work done (for searches that count it themselves).
  void setIterations(std::uint64_t iterations) { stats_.iterations = iterations; }
  /// @brief Reports the state now (`improved` as given).
  void report(bool improved) const;

  [[nodiscard]] bool has() const { return has_; }
  [[nodiscard]] const TeamSolution& solution() const { return solution_; }
  [[nodiscard]] const SolutionFigures& figures() const { return figures_; }
  [[nodiscard]] SolveStats& stats() { return stats_; }
  [[nodiscard]] const SolveStats& stats() const { return stats_; }

  /// @brief The result: the best solution and its figures, the statistics with the
  /// elapsed time and `stoppedBy`, status Feasible when a solution exists, else `none`
  /// (Infeasible when the search space was exhausted, Timeout when it was cut short).
  [[nodiscard]] SolveResult result(SolveStatus none, StopReason stoppedBy) const;

 private:
  const Problem& problem_;
  const Termination& termination_;
  ProgressFn progress_;
  TeamSolution solution_;
  SolutionFigures figures_;
  bool has_ = false;
  SolveStats stats_;
  double nextReport_ = 0.5;
};

}  // namespace sbcorla
