#pragma once
// Problems and helpers several suites share.

#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/model/validator.hpp"

namespace sbcorla::test {

/// The dissertation's example (examples/dissertation: Tables 3.1/3.2, task f1).
Problem dissertation();
/// Its hand-built optimal solution (cost 17).
TeamSolution dissertationSolution(const Problem& dissertation);
/// Every violation of a report, one "[rule] message" per line, for assertion messages.
std::string dump(const ValidationReport& report);

}  // namespace sbcorla::test
