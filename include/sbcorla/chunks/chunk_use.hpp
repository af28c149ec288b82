#pragma once
/// @file chunk_use.hpp
/// @brief Counting the use of stored chunks after a chunk search returned a plan.

#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/store_types.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief After a chunk search returned `solution` (valid): counts one use of each stored
/// chunk the plan is made of (the plan's harvested chunks whose keys are in the store at
/// `location`). Never throws: a store that cannot be written is left alone and the answer
/// says why. The answer goes into the solution's stats ("chunk_use"): {"recorded": n,
/// "plan_chunks": k} or {"recorded": false, "why": ...}. A store another writer holds is
/// waited for up to `options`' lock timeout.
[[nodiscard]] nlohmann::json recordChunkUse(const std::string& location, const Problem& problem,
                                            const TeamSolution& solution, const StoreOptions& options = {});

}  // namespace sbcorla
