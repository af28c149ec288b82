#pragma once
/// @file learning.hpp
/// @brief Offline learning from one team: a teacher search plans for it, its best solution
/// is validated, and the first-level chunks of that solution are harvested (Algorithm 4),
/// ready for the repository. `sbcorla learn` and the experiment runner's learning runs
/// share it.

#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief What learning from one team gives.
struct LearnedPlan {
  SolveResult result;                         ///< the teacher's
  ValidationReport check;                     ///< the validator's verdict on its solution
  std::vector<FirstLevelChunk> chunks;        ///< harvested from it; none when it is invalid
  std::vector<CoalitionTemplate> coalitions;  ///< its coalitions (the third level), likewise
  double harvestSeconds = 0;                  ///< harvesting the first-level chunks (Algorithm 4)
  double coalitionSeconds = 0;                ///< harvesting the coalition templates
};

/// @brief Runs `teacher` on `problem` under `termination`, validates its best solution and,
/// when it is valid, harvests its first-level chunks and its coalition templates.
LearnedPlan learnFrom(Solver& teacher, const Problem& problem, const Termination& termination,
                      const ProgressFn& progress = {});

}  // namespace sbcorla
