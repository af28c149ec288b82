#include "sbcorla/model/solution_figures.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "adjacency.hpp"

namespace sbcorla {

bool nearlyEqual(double a, double b, double tol) {
  const double scale = std::max({1.0, std::fabs(a), std::fabs(b)});
  return std::fabs(a - b) <= tol * scale;
}

namespace {

/// Who feeds each node and which nodes feed each goal, built once per solution, so that the
/// closures of many robots cost one pass over the edges.
class Feeders {
 public:
  explicit Feeders(const TeamSolution& solution) : n_(static_cast<std::uint32_t>(solution.nodes.size())) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> arcs;  // (to, from)
    for (const SolutionEdge& e : solution.edges) {
      if (e.from.isGoal() || e.from.index >= n_) continue;
      if (e.to.isGoal())
        goalArcs_.emplace_back(e.to.index, e.from.index);
      else if (e.to.index < n_)
        arcs.emplace_back(e.to.index, e.from.index);
    }
    feeders_.build(n_, arcs, false);
    seen_.assign(n_, kNoId);
  }

  /// The nodes that reach goal:robot, sorted.
  std::vector<std::uint32_t> closure(RobotId robot) {
    ++round_;
    std::vector<std::uint32_t> stack, out;
    for (const auto& [goal, from] : goalArcs_)
      if (goal == robot) stack.push_back(from);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      if (seen_[v] == round_) continue;
      seen_[v] = round_;
      out.push_back(v);
      for (std::uint32_t u : feeders_[v]) stack.push_back(u);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::uint32_t n_;
  detail::Adjacency feeders_;                                      ///< per node, its feeders
  std::vector<std::pair<std::uint32_t, std::uint32_t>> goalArcs_;  ///< (goal robot, feeder)
  std::vector<std::uint32_t> seen_;
  std::uint32_t round_ = 0;
};

double productOver(const Problem& problem, const TeamSolution& solution, const std::vector<std::uint32_t>& nodes) {
  double p = 1.0;
  for (std::uint32_t n : nodes)
    p *= problem.estimates.of(problem.team, solution.nodes[n].robot, solution.nodes[n].schema);
  return p;
}

}  // namespace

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
    Feeders feeders(solution);
    std::erase_if(f.assigned,
                  [&](RobotId r) { return productOver(problem, solution, feeders.closure(r)) < floor - 1e-12; });
  }
  f.complete = team.robotCount() > 0 && f.assigned.size() == team.robotCount();
  return f;
}

std::vector<std::uint32_t> goalClosure(const TeamSolution& solution, RobotId robot) {
  return Feeders(solution).closure(robot);
}

double closureSuccess(const Problem& problem, const TeamSolution& solution, RobotId robot) {
  return productOver(problem, solution, goalClosure(solution, robot));
}

int compareSolutions(const SolutionFigures& a, const SolutionFigures& b) {
  if (a.assigned.size() != b.assigned.size()) return a.assigned.size() > b.assigned.size() ? -1 : 1;
  if (!nearlyEqual(a.cost, b.cost)) return a.cost < b.cost ? -1 : 1;
  if (!nearlyEqual(a.successProbability, b.successProbability))
    return a.successProbability > b.successProbability ? -1 : 1;
  return 0;
}

}  // namespace sbcorla
