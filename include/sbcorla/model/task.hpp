#pragma once
/// @file task.hpp
/// @brief A task (the types every robot must obtain) and a problem (team + task).

#include <optional>
#include <string>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/success_estimates.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla {

/// @brief The information types every robot must obtain at its goal node.
struct Task {
  std::string name;
  std::vector<TypeId> required;  ///< non-empty, distinct
  /// A robot counts as served only if the product of the success estimates over its goal
  /// closure is at least this (unset: any probability).
  std::optional<double> minSuccess{};
};

/// @brief Throws std::invalid_argument unless `task` is non-empty, distinct, refers to
/// types of `team` and has a `minSuccess` in [0, 1] when set.
void checkTask(const Team& team, const Task& task);

/// @brief A team configuration together with the task it must accomplish, and the success
/// estimates it is judged with (empty: the declared ones).
struct Problem {
  Team team;
  Task task;
  SuccessEstimates estimates{};
};

/// @brief The problem with MSS and MTH replaced by the overrides that are set.
Problem withLimits(const Problem& problem, std::optional<int> maxSubteam, std::optional<int> maxHelp);

}  // namespace sbcorla
