#pragma once
/// @file distributed_study.hpp
/// @brief A study's runs spread over the ranks of one mpirun: rank 0 hands the runs out one
/// at a time and writes every finished one to the one CSV at once (in completion order, as
/// the threads of runStudy do), so that resuming works as in one process; every other rank
/// runs what it is given, one run at a time, each single-threaded as runStudy's, so that its
/// row is the one a single process writes (times aside). A cancellation (a signal to rank 0,
/// or to a rank that runs) abandons the runs in flight: they are not written, a rerun does
/// them again.
///
/// Rank 0 may run several studies (the rounds of a tuning) on the same ranks: the ranks
/// serve runs until rank 0's RankPool is gone.

#include <atomic>

#include "sbcorla/cluster/mpi_world.hpp"
#include "sbcorla/experiment/runner.hpp"

namespace sbcorla {

/// @brief Rank 0's side: the other ranks, each idle or running one run.
class RankPool {
 public:
  /// @brief std::logic_error unless `world` is rank 0's.
  explicit RankPool(const MpiWorld& world);
  /// @brief Tells every other rank to stop serving.
  ~RankPool();
  RankPool(const RankPool&) = delete;
  RankPool& operator=(const RankPool&) = delete;

  /// @brief Runs the pending runs of `study` into `log` on the other ranks (in this process
  /// when there are none: runStudy). `options.jobs` is ignored: one run per rank. Once
  /// cancelled, later calls run nothing.
  StudySummary run(const Study& study, CsvLog& log, const RunnerOptions& options);
  /// @brief run() as a StudyExecutor; the pool must outlive it.
  StudyExecutor executor();

 private:
  const MpiWorld& world_;
  bool cancelled_ = false;
  unsigned sequence_ = 0;  // numbers every run handed out, so that a late cancel names its run
};

/// @brief Every rank but 0: runs what rank 0 sends until it says stop. `cancel` (this
/// process's signal flag; may be null) abandons the run in flight.
void serveRuns(const MpiWorld& world, const std::atomic<bool>* cancel);

}  // namespace sbcorla
