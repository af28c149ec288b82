#pragma once
/// @file validator.hpp
/// @brief Checks a team solution against every rule of spec section 3 and reports all
/// broken rules, not only the first.

#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief The rule a violation breaks (the names of the conformance manifest).
enum class Rule : unsigned char {
  Reference,  ///< a name or index that the team or the file does not define
  Instance,   ///< duplicate instance, role inconsistent with the schema
  About,      ///< partner missing, present on a non-relational instance, or not another robot
  Sensor,     ///< robot lacks the sensors of the schema
  Edge,       ///< local edge across robots, wrong type, edge out of a goal
  Link,       ///< send/receive pairing broken
  Subject,    ///< information about the wrong robot
  Goal,       ///< goal edge of a wrong type, across robots, or twice for one type
  Feed,       ///< an input not fed exactly once
  Cycle,      ///< the graph has a directed cycle
  Idle,       ///< a node without a path to any goal
  Mth,        ///< a robot links to more than max_help robots
  Mss,        ///< a goal draws on more than max_subteam robots
  Figures,    ///< reported cost/assigned/complete/probability disagree with the graph
};

/// @brief Lower-case rule name ("subject", "mss", ...).
std::string_view ruleName(Rule rule);

/// @brief One broken rule, with a message naming the nodes, robots and types involved.
struct Violation {
  Rule rule;
  std::string message;
};

/// @brief The verdict on a solution: every violation found, and its figures.
struct ValidationReport {
  std::vector<Violation> violations;
  SolutionFigures figures;  ///< meaningful when the graph's ids are in range

  [[nodiscard]] bool valid() const { return violations.empty(); }
  [[nodiscard]] bool has(Rule rule) const;
};

/// @brief Validates `solution` for `problem` (spec section 3).
ValidationReport validate(const Problem& problem, const TeamSolution& solution);

}  // namespace sbcorla
