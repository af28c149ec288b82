#include "sbcorla/online/plan_change.hpp"

#include <algorithm>
#include <map>
#include <set>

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

PlanChange planChange(const Problem& before, const TeamSolution& a, const Problem& after, const TeamSolution& b) {
  std::map<std::string, std::string> flowA, flowB;
  for (RobotId r = 0; r < before.team.robotCount(); ++r)
    if (auto f = flowSignature(before, a, r); !f.empty()) flowA[before.team.robot(r).id] = std::move(f);
  for (RobotId r = 0; r < after.team.robotCount(); ++r)
    if (auto f = flowSignature(after, b, r); !f.empty()) flowB[after.team.robot(r).id] = std::move(f);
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
