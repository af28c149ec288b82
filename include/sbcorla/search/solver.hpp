#pragma once
/// @file solver.hpp
/// @brief The one interface every search implements: solve(problem, termination) returns
/// the best solution found with a status and statistics.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

/// @brief Outcome of a search.
enum class SolveStatus : unsigned char {
  Optimal,     ///< proven first in the order of solutions
  Feasible,    ///< a solution, optimality not proven
  Infeasible,  ///< the search space was exhausted without a solution
  Timeout,     ///< stopped (time, budget or cancellation) before any solution
};
std::string_view statusName(SolveStatus status);

/// @brief What every solver reports; `extra` holds solver-specific figures.
struct SolveStats {
  double firstSolutionSeconds = -1;  ///< -1 when none was found
  double bestSolutionSeconds = -1;
  double elapsedSeconds = 0;
  std::uint64_t iterations = 0;  ///< solver's unit of work (orderings for CA/RA)
  std::uint64_t improvements = 0;
  StopReason stoppedBy = StopReason::Completed;
  nlohmann::json extra = nlohmann::json::object();

  /// @brief All of it as JSON (the solution file's `stats`).
  [[nodiscard]] nlohmann::json toJson() const;
};

/// @brief The best solution found (the empty solution when none), its figures, status, stats.
struct SolveResult {
  SolveStatus status = SolveStatus::Timeout;
  TeamSolution solution;
  SolutionFigures figures;
  SolveStats stats;
};

/// @brief A progress report, sent on improvements and periodically during long runs.
struct ProgressEvent {
  double elapsedSeconds = 0;
  std::uint64_t iterations = 0;
  bool improved = false;
  const SolutionFigures* best = nullptr;  ///< null until a solution exists
  std::string_view source;  ///< the member that found it (portfolio solvers), else empty
  const TeamSolution* solution = nullptr;  ///< the best solution (set on improvements), else null
};
using ProgressFn = std::function<void(const ProgressEvent&)>;

/// @brief A search. Parameters are given (and validated) at construction.
class Solver {
 public:
  virtual ~Solver() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// @brief Runs until done or `termination` says stop; returns the best found (anytime).
  virtual SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) = 0;
};

}  // namespace sbcorla
