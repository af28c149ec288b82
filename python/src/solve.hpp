#pragma once
// The solve request of the Python module: everything `sbcorla.solve(...)` asks for, as plain
// C++ (no Python in it), and the one function that answers it through the service layer
// (service::SolveJob), which does what `sbcorla solve` does around the search.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla::python {

/// One progress report as the module hands it to Python: when, who, and the best so far.
struct ProgressUpdate {
  double elapsedSeconds = 0;
  std::string source;          ///< the portfolio member that found it, else empty
  std::size_t assigned = 0;    ///< robots the best so far serves (0 before any)
  std::optional<double> cost;  ///< its cost, nullopt before any solution
  std::uint64_t iterations = 0;
  bool improved = false;
};

struct SolveRequest {
  std::shared_ptr<const Problem> problem;
  std::string algorithm = "hybrid";
  nlohmann::json params = nlohmann::json::object();  ///< the registry's keys, as `--set` takes them
  std::optional<double> timeLimit = 10.0;            ///< seconds from the request's start; nullopt: none
  std::optional<std::uint64_t> seed, trials;         ///< `--seed`, `--trials`
  std::optional<double> memoryLimitMb;               ///< nullopt: half the machine's memory, as the command
  /// A solution file to start from (`--start`), or a solution of this problem (written to a
  /// temporary file for the solvers, which read starts from files).
  std::optional<std::string> startFile;
  std::optional<TeamSolution> start;
  /// A learned store for the solvers that read one: a location, or one already opened.
  std::string repository;
  std::shared_ptr<LearnedStore> store;
  /// Called from the search's threads (it must be thread-safe and quick).
  std::function<void(const ProgressUpdate&)> progress;
  /// Any of these set ends the search with the best solution so far (status feasible, or
  /// timeout without one; stopped_by cancelled). Each must outlive the call.
  std::vector<const std::atomic<bool>*> cancel;
};

struct SolveReply {
  std::string algorithm;
  SolveResult result;                 ///< its solution has passed the validator
  nlohmann::json stats;               ///< exactly the solution file's `stats` (with `status`)
  std::string summary;                ///< the solver's line on the result, as `sbcorla solve` prints it
  bool outOfMemory = false;           ///< the search ran out of memory: the result is the best reported before
  std::vector<std::string> warnings;  ///< what the search warned of (EL: a maximum exceeded)
};

/// Runs the request as `sbcorla solve` runs a search: the registry's parameters (unknown
/// keys, wrong types and values out of range refused by the registry's message), the time
/// limit counted from the call, the memory limit, cancellation, the best solution reported
/// before an out-of-memory, the validator on the answer. Throws std::invalid_argument for a
/// bad request, InputError for an unreadable start file, std::logic_error when a solver
/// returned an invalid solution.
SolveReply runSolveRequest(const SolveRequest& request);

}  // namespace sbcorla::python
