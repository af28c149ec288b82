#pragma once
/// @file runner.hpp
/// @brief Executes a study's runs: each run single-threaded (EL with one evaluation
/// thread) so that its results do not depend on how many run at once, on a pool of
/// worker threads; each finished run is appended to the CSV at once (completion order),
/// runs already in the CSV are skipped, and a cancellation abandons the runs in flight
/// (they are not written, so a rerun does them again).

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sbcorla/experiment/csv_log.hpp"
#include "sbcorla/experiment/run_record.hpp"
#include "sbcorla/experiment/study.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

/// @brief Where one run may write and how it is stopped.
struct RunContext {
  /// @brief The run's stop flag: the runner raises it to cancel; the run raises it itself
  /// to stop a solver at its first solution. Never null.
  std::atomic<bool>* stop = nullptr;
  /// @brief The study's termination (its cancellation), whose child every run's is; null:
  /// runs stop only by their own limits and `stop`.
  const Termination* study = nullptr;
  std::filesystem::path traceDir;    ///< EL traces (runs with `trace`); the CSV's directory + name
  std::filesystem::path scratchDir;  ///< temporary chunk repositories (learn_then_eca)
};

/// @brief Runs one run: generates the team, runs the solver(s), validates every solution.
/// A run that fails (a solver's exception, an unwritable trace directory) does not throw:
/// its record has status "error", valid false and the message in `note`.
RunRecord executeRun(const RunSpec& spec, const RunContext& context);

/// @brief Where a study stands, sent after every finished run.
struct StudyProgress {
  std::size_t total = 0;    ///< runs in the study
  std::size_t skipped = 0;  ///< already in the CSV when it started
  std::size_t done = 0;     ///< finished and written by this invocation
  std::size_t invalid = 0;  ///< of those, with a solution the validator rejected (or an error)
  double elapsedSeconds = 0;
  const RunRecord* last = nullptr;  ///< the run just written
};

struct RunnerOptions {
  unsigned jobs = 0;                                   ///< worker threads; 0: the hardware's concurrency
  const std::atomic<bool>* cancel = nullptr;           ///< raised (e.g. by Ctrl-C): abandon and return
  std::function<void(const StudyProgress&)> progress;  ///< called under a lock
  std::filesystem::path traceDir;                      ///< default: <csv stem>-traces beside the CSV
  std::filesystem::path scratchDir;                    ///< default: the system's temporary directory
};

struct StudySummary {
  StudyProgress progress;  ///< the final counts
  bool cancelled = false;  ///< stopped before every run was done
};

/// @brief Where the runs of a study into `log` write: the options' directories, or their
/// defaults (the traces beside the CSV, the scratch repositories in the system's temporary
/// directory). No stop flag and no study termination yet.
RunContext studyRunContext(const CsvLog& log, const RunnerOptions& options);

/// @brief The runs of `study` whose key is not among `rows` (a CSV's rows, identity cells
/// first), in study order.
std::vector<const RunSpec*> pendingRuns(const Study& study, const std::vector<std::vector<std::string>>& rows);

/// @brief Runs the pending runs of `study` into `log` (whose header must be recordColumns()).
StudySummary runStudy(const Study& study, CsvLog& log, const RunnerOptions& options);

/// @brief What runs a study's pending runs into a log: runStudy (this process's threads) or,
/// from the cluster layer, the ranks of an mpirun. Whatever runs them, the rows are the same.
using StudyExecutor = std::function<StudySummary(const Study& study, CsvLog& log, const RunnerOptions& options)>;

}  // namespace sbcorla
