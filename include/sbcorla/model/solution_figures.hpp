#pragma once
/// @file solution_figures.hpp
/// @brief Cost, success probability, assigned robots and the order of solutions.

#include <cstdint>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief The figures section 3 defines for a solution graph.
struct SolutionFigures {
  std::vector<RobotId> assigned;  ///< ascending robot ids whose goal has every required type
  bool complete = false;          ///< every robot of a non-empty team assigned
  double cost = 0.0;              ///< node costs + sensor costs once per robot and sensor
  double successProbability = 1.0;
};

/// @brief Computes the figures of any graph (valid or not) whose ids are in range. Success
/// probabilities are the problem's estimates; with a task's `minSuccess`, a robot whose
/// goal closure succeeds less often is not assigned.
SolutionFigures computeFigures(const Problem& problem, const TeamSolution& solution);

/// @brief Instances with a path to `robot`'s goal node (its goal closure), ascending.
std::vector<std::uint32_t> goalClosure(const TeamSolution& solution, RobotId robot);

/// @brief The probability that every instance of `robot`'s goal closure succeeds: the
/// product of their estimates (1 for a robot without goal edges).
double closureSuccess(const Problem& problem, const TeamSolution& solution, RobotId robot);

/// @brief The order of solutions: more assigned robots, then lower cost, then higher
/// success probability. Returns a negative value when `a` comes first, positive when
/// `b` does, 0 when they tie (costs and probabilities compared to 1e-9 relative).
int compareSolutions(const SolutionFigures& a, const SolutionFigures& b);

/// @brief True when `a` strictly precedes `b` in the order of solutions.
inline bool isBetter(const SolutionFigures& a, const SolutionFigures& b) { return compareSolutions(a, b) < 0; }

/// @brief |a - b| <= tol * max(1, |a|, |b|).
bool nearlyEqual(double a, double b, double tol = 1e-9);

}  // namespace sbcorla
