#pragma once
/// @file learn_request.hpp
/// @brief Offline learning as a front end asks for it (`sbcorla learn`, the Python module):
/// a teacher search plans for one team (a solve request), its best solution is validated,
/// its first-level chunks and coalition templates are harvested and stored in a repository,
/// both in one transaction. The repository is opened for writing before the teacher
/// runs, so that one that cannot take the chunks is known before any work.

#include <memory>
#include <string>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/service/solve_request.hpp"

namespace sbcorla::service {

/// @brief What to learn from.
struct LearnRequest {
  /// The teacher's request; its `repository` is ignored: a teacher that reads a store reads
  /// `repository` below. Its time limit may be none (EL ends by its own budget).
  SolveRequest teacher;
  std::string repository;     ///< the store the chunks go to (created when missing)
  StoreOptions storeOptions;  ///< how it is opened (the lock timeout: learning writes it)
};

/// @brief What learning gave.
struct LearnOutcome {
  SolveOutcome teacher;  ///< the teacher's answer (valid), its stats and summary
  std::size_t chunksHarvested = 0, coalitionsHarvested = 0;
  StoreResult chunks, coalitions;                  ///< what storing them did
  std::size_t chunkTotal = 0, coalitionTotal = 0;  ///< in the store afterwards
  double harvestSeconds = 0;                       ///< harvesting both levels
};

/// @brief A checked learning request: the store opened for writing and the teacher built.
class LearnJob {
 public:
  /// @brief Throws RequestError (the teacher's request) and InputError (as SolveJob does, and
  /// for a store that cannot be written or that another writer held past the lock timeout).
  explicit LearnJob(LearnRequest request);
  [[nodiscard]] const SolveJob& teacher() const { return teacher_; }
  [[nodiscard]] const std::shared_ptr<LearnedStore>& store() const { return store_; }
  /// @brief Runs the teacher, harvests and stores.
  LearnOutcome run();

 private:
  std::shared_ptr<LearnedStore> store_;
  SolveJob teacher_;
  std::string location_;
};

}  // namespace sbcorla::service
