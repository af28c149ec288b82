#include "sbcorla/model/solution_figures.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sbcorla {

bool nearlyEqual(double a, double b, double tol) {
  const double scale = std::max({1.0, std::fabs(a), std::fabs(b)});
  return std::fabs(a - b) <= tol * scale;
}

SolutionFigures computeFigures(const Problem& problem, const TeamSolution& solution) {
  const Team& team = problem.team;
  SolutionFigures f;
  std::vector<std::pair<RobotId, SensorId>> active;
  for (const SchemaInstance& n : solution.nodes) {
    const Schema& s = team.schema(n.schema);
    f.cost += s.cost;
    f.successProbability *= problem.estimates.of(team, n.robot, n.schema);
    for (SensorId sensor : s.sensors) active.emplace_back(n.robot, sensor);
  }
  std::sort(active.begin(), active.end());
  active.erase(std::unique(active.begin(), active.end()), active.end());
  for (const auto& [robot, sensor] : active) f.cost += team.sensor(sensor).cost;

  // (robot, required-type position) pairs present at goal nodes.
  const auto& required = problem.task.required;
  std::vector<std::pair<RobotId, std::size_t>> served;
  for (const SolutionEdge& e : solution.edges) {
    if (!e.to.isGoal() || e.to.index >= team.robotCount()) continue;
    auto it = std::find(required.begin(), required.end(), e.info);
    if (it != required.end()) served.emplace_back(e.to.index, static_cast<std::size_t>(it - required.begin()));
  }
  std::sort(served.begin(), served.end());
  served.erase(std::unique(served.begin(), served.end()), served.end());
  for (std::size_t i = 0; i < served.size();) {
    std::size_t j = i;
    while (j < served.size() && served[j].first == served[i].first) ++j;
    if (j - i == required.size()) f.assigned.push_back(served[i].first);
    i = j;
  }
  if (problem.task.minSuccess) {
    const double floor = *problem.task.minSuccess;
    std::erase_if(f.assigned, [&](RobotId r) { return closureSuccess(problem, solution, r) < floor - 1e-12; });
  }
  f.complete = team.robotCount() > 0 && f.assigned.size() == team.robotCount();
  return f;
}

std::vector<std::uint32_t> goalClosure(const TeamSolution& solution, RobotId robot) {
  std::vector<std::vector<std::uint32_t>> feeders(solution.nodes.size());
  std::vector<std::uint32_t> stack;
  for (const SolutionEdge& e : solution.edges) {
    if (e.from.isGoal() || e.from.index >= solution.nodes.size()) continue;
    if (e.to.isGoal()) {
      if (e.to.index == robot) stack.push_back(e.from.index);
    } else if (e.to.index < solution.nodes.size()) {
      feeders[e.to.index].push_back(e.from.index);
    }
  }
  std::vector<bool> seen(solution.nodes.size(), false);
  std::vector<std::uint32_t> closure;
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    if (seen[n]) continue;
    seen[n] = true;
    closure.push_back(n);
    for (std::uint32_t from : feeders[n]) stack.push_back(from);
  }
  std::sort(closure.begin(), closure.end());
  return closure;
}

double closureSuccess(const Problem& problem, const TeamSolution& solution, RobotId robot) {
  double p = 1.0;
  for (std::uint32_t n : goalClosure(solution, robot)) {
    const SchemaInstance& node = solution.nodes[n];
    p *= problem.estimates.of(problem.team, node.robot, node.schema);
  }
  return p;
}

int compareSolutions(const SolutionFigures& a, const SolutionFigures& b) {
  if (a.assigned.size() != b.assigned.size()) return a.assigned.size() > b.assigned.size() ? -1 : 1;
  if (!nearlyEqual(a.cost, b.cost)) return a.cost < b.cost ? -1 : 1;
  if (!nearlyEqual(a.successProbability, b.successProbability))
    return a.successProbability > b.successProbability ? -1 : 1;
  return 0;
}

}  // namespace sbcorla
