#include "sbcorla/online/plan_change.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sbcorla/model/solution_figures.hpp"

namespace sbcorla {
namespace {

std::set<PlanLink> linksOf(const Problem& p, const TeamSolution& s) {
  std::set<PlanLink> links;
  for (const SolutionEdge& e : s.edges) {
    if (e.from.isGoal() || e.to.isGoal()) continue;
    const RobotId from = s.nodes[e.from.index].robot, to = s.nodes[e.to.index].robot;
    if (from != to) links.insert({p.team.robot(from).id, p.team.robot(to).id, p.team.infoType(e.info).name});
  }
  return links;
}

}  // namespace

std::string flowSignature(const Problem& problem, const TeamSolution& plan, RobotId robot) {
  const Team& team = problem.team;
  const auto closure = goalClosure(plan, robot);
  std::map<std::uint32_t, std::string> names;
  for (auto n : closure) {
    const SchemaInstance& i = plan.nodes[n];
    names[n] = team.robot(i.robot).id + "/" + team.schema(i.schema).name + "/" +
               std::string(i.role == Role::None ? "-" : roleName(i.role)) + "/" +
               (i.about == kNoId ? std::string("-") : team.robot(i.about).id);
  }
  std::vector<std::string> parts;
  for (const auto& [n, text] : names) parts.push_back("node " + text);
  for (const SolutionEdge& e : plan.edges) {
    if (e.from.isGoal() || !names.contains(e.from.index)) continue;
    const std::string to = e.to.isGoal() ? (e.to.index == robot ? std::string("goal") : std::string())
                                         : (names.contains(e.to.index) ? names[e.to.index] : std::string());
    if (!to.empty()) parts.push_back("edge " + names[e.from.index] + ">" + to + ":" + team.infoType(e.info).name);
  }
  std::sort(parts.begin(), parts.end());
  std::string out;
  for (const auto& p : parts) out += p + ";";
  return out;
}

namespace {

/// Every robot's flowSignature in `plan` at once, by robot id: one pass over the plan for
/// the node names and the edges, then one closure per robot with a goal edge (the same text
/// as flowSignature, without rebuilding the plan's edges for each robot).
std::map<std::string, std::string> flowsOf(const Problem& problem, const TeamSolution& plan) {
  const Team& team = problem.team;
  const auto nodes = static_cast<std::uint32_t>(plan.nodes.size());
  std::vector<std::vector<std::uint32_t>> feeders(nodes), outEdges(nodes), goals(team.robotCount());
  for (std::uint32_t k = 0; k < plan.edges.size(); ++k) {
    const SolutionEdge& e = plan.edges[k];
    if (e.from.isGoal() || e.from.index >= nodes) continue;
    outEdges[e.from.index].push_back(k);
    if (e.to.isGoal()) {
      if (e.to.index < goals.size()) goals[e.to.index].push_back(e.from.index);
    } else if (e.to.index < nodes) {
      feeders[e.to.index].push_back(e.from.index);
    }
  }
  std::vector<std::string> names(nodes);
  for (std::uint32_t n = 0; n < nodes; ++n) {
    const SchemaInstance& i = plan.nodes[n];
    names[n] = team.robot(i.robot).id + "/" + team.schema(i.schema).name + "/" +
               std::string(i.role == Role::None ? "-" : roleName(i.role)) + "/" +
               (i.about == kNoId ? std::string("-") : team.robot(i.about).id);
  }
  std::map<std::string, std::string> out;
  std::vector<RobotId> mark(nodes, kNoId);  // the robot whose closure holds the node
  std::vector<std::uint32_t> stack, closure;
  std::vector<std::string> parts;
  for (RobotId r = 0; r < goals.size(); ++r) {
    if (goals[r].empty()) continue;
    closure.clear();
    stack = goals[r];
    while (!stack.empty()) {
      const std::uint32_t n = stack.back();
      stack.pop_back();
      if (mark[n] == r) continue;
      mark[n] = r;
      closure.push_back(n);
      for (std::uint32_t from : feeders[n]) stack.push_back(from);
    }
    parts.clear();
    for (auto n : closure) parts.push_back("node " + names[n]);
    for (auto n : closure)
      for (auto k : outEdges[n]) {
        const SolutionEdge& e = plan.edges[k];
        if (e.to.isGoal()) {
          if (e.to.index == r) parts.push_back("edge " + names[n] + ">goal:" + team.infoType(e.info).name);
        } else if (e.to.index < nodes && mark[e.to.index] == r) {
          parts.push_back("edge " + names[n] + ">" + names[e.to.index] + ":" + team.infoType(e.info).name);
        }
      }
    std::sort(parts.begin(), parts.end());
    std::string text;
    for (const auto& p : parts) text += p + ";";
    out[team.robot(r).id] = std::move(text);
  }
  return out;
}

}  // namespace

PlanChange planChange(const Problem& before, const TeamSolution& a, const Problem& after, const TeamSolution& b) {
  const auto flowA = flowsOf(before, a), flowB = flowsOf(after, b);
  PlanChange change;
  std::set<std::string> ids;
  for (const auto& [id, f] : flowA) ids.insert(id);
  for (const auto& [id, f] : flowB) ids.insert(id);
  for (const auto& id : ids) {
    const auto ia = flowA.find(id), ib = flowB.find(id);
    if (ia == flowA.end() || ib == flowB.end() || ia->second != ib->second) change.robotsChanged.push_back(id);
  }
  const auto la = linksOf(before, a), lb = linksOf(after, b);
  std::set_difference(lb.begin(), lb.end(), la.begin(), la.end(), std::back_inserter(change.linksAdded));
  std::set_difference(la.begin(), la.end(), lb.begin(), lb.end(), std::back_inserter(change.linksRemoved));
  return change;
}

}  // namespace sbcorla
