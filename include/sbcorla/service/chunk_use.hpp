#pragma once
/// @file chunk_use.hpp
/// @brief The repository a request names, checked before the search, and the uses of its
/// chunks counted after a chunk search.

#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::service {

/// @brief Opens `path` read-only and closes it: throws InputError naming the file for one
/// that is not a repository or of a newer schema.
void checkRepository(const std::string& path);

/// @brief After a chunk search returned `solution` (valid): counts one use of each stored
/// chunk the plan is made of (the plan's harvested chunks whose keys are in the repository).
/// Never throws: a repository that cannot be written is left alone and the answer says why.
/// The answer goes into the solution's stats ("chunk_use").
[[nodiscard]] nlohmann::json recordChunkUse(const std::string& path, const Problem& problem,
                                            const TeamSolution& solution);

}  // namespace sbcorla::service
