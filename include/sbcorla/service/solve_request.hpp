#pragma once
/// @file solve_request.hpp
/// @brief One search as a front end asks for it: the problem, the algorithm and its
/// parameters, a repository, a start, the limits and where progress goes; and all that
/// `sbcorla solve` does before and after the search: the checks of the request (parameters,
/// repository, start) before any work, the time limit counted from the request's start less
/// a reserve for what follows, the memory budget, the best solution reported before memory
/// ran out, the validation of the answer, its statistics and the chunk uses it counts. The
/// command, the Python module and the planning server share it.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/model/task.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::service {

/// @brief A request that cannot be run as given (an unknown algorithm, a parameter it does
/// not take or out of range, a missing repository it needs). The command exits 2 with it;
/// the Python module raises ValueError. Files with a line to name raise InputError instead.
class RequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// @brief The share of the machine's memory a search may hold by default.
inline constexpr double kDefaultMemoryShare = 0.5;
/// @brief The limit in bytes for Termination::memoryLimit: `megabytes`, or by default
/// kDefaultMemoryShare of the machine (0 when the machine's memory cannot be read).
std::uint64_t memoryLimitBytes(const std::optional<double>& megabytes);

/// @brief What to run.
struct SolveRequest {
  Problem problem;
  std::string algorithm = "hybrid";
  /// The solver's parameters by key (`NAME.KEY` for a portfolio's member NAME).
  nlohmann::json parameters = nlohmann::json::object();
  /// A learned store's location (store_factory.hpp): required by the solvers that need one,
  /// read by those that can use one ("": none). A missing one is an error for the first, a
  /// warning for the others; it is never created.
  std::string repository;
  /// An opened store, used instead of `repository` (a front end that keeps one open).
  std::shared_ptr<LearnedStore> store;
  /// How `repository` is opened (the lock timeout of counting chunk uses, a write).
  StoreOptions storeOptions;
  /// A solution file to start from (the startable solvers); it must be a valid solution of
  /// the problem ("": none).
  std::string startFile;
  /// Seconds for the whole request, counted from `started` (reading the problem included),
  /// less a reserve for validating and writing the answer (nullopt: no limit).
  std::optional<double> timeLimitSeconds = 10;
  bool reserveForWriting = true;  ///< keep the reserve from the search
  Termination::Clock::time_point started = Termination::Clock::now();
  std::optional<double> memoryLimitMb;  ///< nullopt: kDefaultMemoryShare of the machine
  /// Any of these raised: stop and return the best so far (a signal, a caller's token). Each
  /// must outlive the run.
  std::vector<const std::atomic<bool>*> cancel;
  ProgressFn progress;        ///< improvements and periodic reports
  SearchHooks hooks;          ///< warnings, generations
  bool countChunkUse = true;  ///< count the uses of the stored chunks the plan is made of
  /// The processes the islands of `--algo el` are spread over (MPI ranks; every process makes
  /// the same request). Null: this process runs them all. Only for an algorithm that has
  /// `islands` (RequestError otherwise).
  std::shared_ptr<IslandExchange> islands;
};

/// @brief What a request gave.
struct SolveOutcome {
  SolveResult result;  ///< its solution has passed the validator
  /// The solution file's `stats`: the search's, with `status` and `chunk_use`.
  nlohmann::json stats;
  std::string summary;                ///< the solver's line for people
  std::vector<std::string> warnings;  ///< after the search: robot types no chunk covers
  /// "N of M robots not served (...)": which robots the plan leaves and why; empty when all are.
  std::string unserved;
  /// Set when memory ran out: the answer is the best solution reported before it.
  std::optional<std::string> outOfMemory;
};

/// @brief A checked request, ready to run.
class SolveJob {
 public:
  /// @brief Checks `request` and builds its solver: throws RequestError for a request that
  /// cannot run and InputError for a bad start file. Nothing is searched yet.
  explicit SolveJob(SolveRequest request);
  ~SolveJob();
  SolveJob(SolveJob&&) noexcept;
  SolveJob& operator=(SolveJob&&) = delete;
  SolveJob(const SolveJob&) = delete;
  SolveJob& operator=(const SolveJob&) = delete;

  /// @brief Warnings found while checking (an optional repository that does not exist).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  [[nodiscard]] const SolverEntry& entry() const { return *entry_; }
  [[nodiscard]] const SolveRequest& request() const { return request_; }
  /// @brief Counts the time limit from `started` rather than the request's own start (a
  /// job that waited in a queue before it ran).
  void restartClock(Termination::Clock::time_point started) { request_.started = started; }

  /// @brief Runs the search once; throws std::logic_error when the solver returned an
  /// invalid solution (a bug).
  SolveOutcome run();

 private:
  SolveRequest request_;
  const SolverEntry* entry_ = nullptr;
  std::unique_ptr<Solver> solver_;
  std::string chunkRepository_;  // counted after the search
  std::vector<std::string> warnings_;
};

/// @brief SolveJob(request).run().
SolveOutcome solve(SolveRequest request);

}  // namespace sbcorla::service
