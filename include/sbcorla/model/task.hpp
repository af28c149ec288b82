#pragma once
/// @file task.hpp
/// @brief A task (the types every robot must obtain) and a problem (team + task).

#include <optional>
#include <string>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla {

/// @brief The information types every robot must obtain at its goal node.
struct Task {
  std::string name;
  std::vector<TypeId> required;  ///< non-empty, distinct
};

/// @brief Throws std::invalid_argument unless `task` is non-empty, distinct and refers
/// to types of `team`.
void checkTask(const Team& team, const Task& task);

/// @brief A team configuration together with the task it must accomplish.
struct Problem {
  Team team;
  Task task;
};

/// @brief The problem with MSS and MTH replaced by the overrides that are set.
Problem withLimits(const Problem& problem, std::optional<int> maxSubteam, std::optional<int> maxHelp);

}  // namespace sbcorla
