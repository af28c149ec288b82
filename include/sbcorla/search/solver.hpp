#pragma once
/// @file solver.hpp
/// @brief The one interface every search implements: solve(problem, termination) returns
/// the best solution found with a status and statistics.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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
/// @brief "completed", "time_limit", "iteration_limit", "cancelled" or "memory_limit".
std::string_view stopReasonName(StopReason reason);

/// @brief Robots of one type that no learned chunk gives what the task requires.
struct UncoveredRobots {
  std::string robotType;
  std::vector<std::string> robots;        ///< their ids
  std::vector<std::string> missingTypes;  ///< the required types no chunk gives them
};

/// @brief What an evolutionary search reports of its run.
struct EvolutionFigures {
  int generations = 0;     ///< the last generation evolved (0: the initial population only)
  std::string stop;        ///< why it stopped ("generations", "no_improvement", "complete", ...)
  double bestFitness = 0;  ///< the fittest individual's fitness over all generations
};

/// @brief What every solver reports. `extra` holds solver-specific figures as the solution
/// file shows them; the typed fields beside it are those that other code reads.
struct SolveStats {
  double firstSolutionSeconds = -1;  ///< -1 when none was found
  double bestSolutionSeconds = -1;
  double elapsedSeconds = 0;
  std::uint64_t iterations = 0;  ///< solver's unit of work (orderings for CA/RA)
  std::uint64_t improvements = 0;
  StopReason stoppedBy = StopReason::Completed;
  nlohmann::json extra = nlohmann::json::object();
  /// Seconds spent before the search proper (CA/RA: potential solutions; the chunk
  /// searches: reading and building chunks); nullopt where a solver does not say.
  std::optional<double> preprocessSeconds;
  /// ECA and ERA: the robots of each type that no chunk covers (left unassigned).
  std::vector<UncoveredRobots> uncovered;
  /// EL: its generations and best fitness.
  std::optional<EvolutionFigures> evolution;
  /// The portfolios: the member whose solution was returned (empty: none, or not a portfolio).
  std::string bestFrom;
  /// Phases (or portfolio members) not started because their estimate from the problem's
  /// size did not fit the time or memory left, each "name: why" (`skipped`).
  std::vector<std::string> skipped;

  /// @brief All of it as JSON (the solution file's `stats`).
  [[nodiscard]] nlohmann::json toJson() const;
};

/// @brief What a search proved about every solution of the problem.
struct SolutionBound {
  std::size_t assignedUpper = 0;    ///< no solution serves more robots
  std::optional<double> costLower;  ///< no solution serving `assignedUpper` robots costs less
};

/// @brief The best solution found (the empty solution when none), its figures, status,
/// stats, and the bound the search proved (searches that prove none leave it empty).
struct SolveResult {
  SolveStatus status = SolveStatus::Timeout;
  TeamSolution solution;
  SolutionFigures figures;
  SolveStats stats;
  std::optional<SolutionBound> bound;
};

/// @brief "0.0123 s", or "none" when no solution was found.
std::string firstSolutionText(const SolveStats& stats);

/// @brief The relative gap between `figures` and `bound` when the bound is on the same
/// number of robots and has a cost, else nullopt (0 for a cost of 0).
std::optional<double> relativeGap(const SolutionFigures& figures, const std::optional<SolutionBound>& bound);

/// @brief A progress report, sent on improvements and periodically during long runs.
struct ProgressEvent {
  double elapsedSeconds = 0;
  std::uint64_t iterations = 0;
  bool improved = false;
  const SolutionFigures* best = nullptr;   ///< null until a solution exists
  std::string_view source;                 ///< the member that found it (portfolio solvers), else empty
  const TeamSolution* solution = nullptr;  ///< the best solution (set on improvements), else null
};
using ProgressFn = std::function<void(const ProgressEvent&)>;

/// @brief The best solution known elsewhere (a portfolio's, or a caller's warm start),
/// asked for by a search that can use it; nullopt when there is none yet. It may be called
/// from the search's thread at any time during `solve`, so it must be thread-safe.
using IncumbentSource = std::function<std::optional<TeamSolution>()>;

/// @brief One generation of an evolutionary search: the fittest pruned individual.
struct GenerationReport {
  int generation = 0;              ///< 0 is the initial population
  double bestFitness = 0;          ///< fitness of the generation's fittest pruned individual
  double cost = 0;                 ///< its cost
  std::size_t complexity = 0;      ///< its number of edges
  std::size_t assigned = 0;        ///< its assigned robots
  std::size_t fulfilledTypes = 0;  ///< its goal edges
  double meanFitness = 0;          ///< mean over the population
  double elapsedSeconds = 0;
};

/// @brief What a caller may hear of a search besides its progress events. A search calls
/// the hooks it has reasons to (EL: both); unset hooks are not called. They are called from
/// the search's thread.
struct SearchHooks {
  /// A warning for people (a normalising maximum exceeded, a sensor dearer than allowed).
  std::function<void(const std::string&)> warning;
  /// After each generation (including the initial population), with the fittest's solution.
  std::function<void(const GenerationReport&, const TeamSolution&)> generation;
};

/// @brief The time and memory a search may still take: what the size estimates are held to.
struct ResourceBudget {
  std::optional<double> seconds;       ///< nullopt: no time limit
  std::optional<std::uint64_t> bytes;  ///< more resident memory it may add; nullopt: no limit
};

/// @brief The budget `termination` leaves now: its time left, and its memory limit's
/// pressure share less what the process holds already.
ResourceBudget budgetOf(const Termination& termination);

/// @brief A search. Parameters are given (and validated) at construction.
class Solver {
 public:
  virtual ~Solver() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// @brief Runs until done or `termination` says stop; returns the best found (anytime).
  virtual SolveResult solve(const Problem& problem, const Termination& termination,
                            const ProgressFn& progress = {}) = 0;
  /// @brief Tells the search that its caller provides incumbents: a search that can use
  /// them (as a start, a cutoff) asks `source`, and need not find a first solution on its
  /// own. Searches that cannot use them ignore it (the default).
  virtual void setIncumbentSource(IncumbentSource source) {  // NOLINT(performance-unnecessary-value-param)
    static_cast<void>(source);
  }
  /// @brief Hooks for what the search reports besides progress (the default ignores them:
  /// a search with no warnings and no generations).
  virtual void setHooks(SearchHooks hooks) {  // NOLINT(performance-unnecessary-value-param)
    static_cast<void>(hooks);
  }
  /// @brief Why this search cannot fit `budget` at this problem's size, estimated from the
  /// team's size before anything is built (e.g. EL's population of n(n-1) links per
  /// channel), or nullopt when it may run. A portfolio does not start a member that says so.
  /// The default: every search fits.
  [[nodiscard]] virtual std::optional<std::string> cannotFit(const Problem& problem,
                                                             const ResourceBudget& budget) const {
    static_cast<void>(problem), static_cast<void>(budget);
    return std::nullopt;
  }
  /// @brief Whether the status and bound of this search stay honest under a task's
  /// min_success (its proofs account for the floor). The registry's guard turns the
  /// others' Optimal into Feasible there and drops their bounds.
  [[nodiscard]] virtual bool provesUnderMinSuccess() const { return false; }
  /// @brief One line for people on a result of this search: its own figures (orderings,
  /// bound, members...). The default names the first solution, the work and the time.
  [[nodiscard]] virtual std::string summary(const SolveResult& result) const;
};

}  // namespace sbcorla
