#include "sbcorla/online/plan_repair.hpp"

#include <algorithm>
#include <unordered_map>

#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"

namespace sbcorla {
namespace {

/// The nodes kept and the edges among them, renumbered.
TeamSolution compact(const TeamSolution& s, const std::vector<bool>& keepNode, const std::vector<bool>& keepEdge) {
  TeamSolution out;
  std::vector<std::uint32_t> index(s.nodes.size(), kNoId);
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i)
    if (keepNode[i]) index[i] = out.add(s.nodes[i]);
  for (std::size_t e = 0; e < s.edges.size(); ++e) {
    if (!keepEdge[e]) continue;
    SolutionEdge edge = s.edges[e];
    edge.from.index = index[edge.from.index];
    if (!edge.to.isGoal()) edge.to.index = index[edge.to.index];
    out.edges.push_back(edge);
  }
  return out;
}

}  // namespace

KeptPlan keepValidPart(const Problem& before, const TeamSolution& plan, const Problem& after) {
  const Team& team = after.team;
  std::unordered_map<std::string, RobotId> byId;
  for (RobotId r = 0; r < team.robotCount(); ++r) byId.emplace(team.robot(r).id, r);
  const auto mapRobot = [&](RobotId old) -> RobotId {
    if (old == kNoId || old >= before.team.robotCount()) return kNoId;
    const auto it = byId.find(before.team.robot(old).id);
    return it == byId.end() ? kNoId : it->second;
  };

  // 1. The plan in the new robots' ids; what cannot exist there is marked dropped.
  TeamSolution mapped;
  std::vector<bool> alive;
  for (const SchemaInstance& n : plan.nodes) {
    SchemaInstance m = n;
    m.robot = mapRobot(n.robot);
    m.about = n.about == kNoId ? kNoId : mapRobot(n.about);
    const bool ok = m.robot != kNoId && (n.about == kNoId || m.about != kNoId) && m.schema < team.schemas().size() &&
                    team.hasSchema(m.robot, m.schema);
    alive.push_back(ok);
    mapped.nodes.push_back(ok ? m : n);
  }
  std::vector<bool> edgeAlive;
  const auto& required = after.task.required;
  for (const SolutionEdge& e : plan.edges) {
    SolutionEdge m = e;
    bool ok = !e.from.isGoal() && e.from.index < alive.size() && alive[e.from.index];
    if (e.to.isGoal()) {
      m.to.index = mapRobot(e.to.index);
      ok = ok && m.to.index != kNoId && std::find(required.begin(), required.end(), e.info) != required.end();
    } else {
      ok = ok && e.to.index < alive.size() && alive[e.to.index];
    }
    edgeAlive.push_back(ok);
    mapped.edges.push_back(m);
  }

  // 2. Instances no longer fed exactly as their schema needs, until none is left.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> fed(mapped.nodes.size(), 0);
    for (std::size_t e = 0; e < mapped.edges.size(); ++e)
      if (edgeAlive[e] && !mapped.edges[e].to.isGoal()) ++fed[mapped.edges[e].to.index];
    for (std::uint32_t i = 0; i < mapped.nodes.size(); ++i) {
      if (!alive[i]) continue;
      const SchemaInstance& n = mapped.nodes[i];
      const auto need = static_cast<int>(team.inputsOf(n.schema, n.role).size()) + (n.role == Role::Receive ? 1 : 0);
      if (fed[i] == need) continue;
      alive[i] = false;
      changed = true;
    }
    for (std::size_t e = 0; e < mapped.edges.size(); ++e) {
      const SolutionEdge& ed = mapped.edges[e];
      if (edgeAlive[e] && (!alive[ed.from.index] || (!ed.to.isGoal() && !alive[ed.to.index]))) edgeAlive[e] = false;
    }
  }

  // 3. Goal edges only of robots still fully served (and reliable enough).
  const auto servedNow = [&] {
    return computeFigures(after, compact(mapped, alive, edgeAlive)).assigned;  // ids are robots: unchanged
  };
  std::vector<RobotId> served = servedNow();
  for (std::size_t e = 0; e < mapped.edges.size(); ++e)
    if (edgeAlive[e] && mapped.edges[e].to.isGoal() &&
        !std::binary_search(served.begin(), served.end(), mapped.edges[e].to.index))
      edgeAlive[e] = false;

  // 4. What no goal needs any more.
  std::vector<bool> needed(mapped.nodes.size(), false);
  std::vector<std::vector<std::uint32_t>> feeders(mapped.nodes.size());
  std::vector<std::uint32_t> stack;
  for (std::size_t e = 0; e < mapped.edges.size(); ++e) {
    if (!edgeAlive[e]) continue;
    const SolutionEdge& ed = mapped.edges[e];
    if (ed.to.isGoal())
      stack.push_back(ed.from.index);
    else
      feeders[ed.to.index].push_back(ed.from.index);
  }
  while (!stack.empty()) {
    const auto v = stack.back();
    stack.pop_back();
    if (needed[v]) continue;
    needed[v] = true;
    for (auto u : feeders[v]) stack.push_back(u);
  }
  for (std::uint32_t i = 0; i < mapped.nodes.size(); ++i) alive[i] = alive[i] && needed[i];
  for (std::size_t e = 0; e < mapped.edges.size(); ++e) {
    const SolutionEdge& ed = mapped.edges[e];
    if (edgeAlive[e] && (!alive[ed.from.index] || (!ed.to.isGoal() && !alive[ed.to.index]))) edgeAlive[e] = false;
  }

  KeptPlan kept;
  kept.solution = compact(mapped, alive, edgeAlive);
  if (!validate(after, kept.solution).valid()) kept.solution = {};  // never hand on an invalid part
  kept.served = computeFigures(after, kept.solution).assigned;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    if (!std::binary_search(kept.served.begin(), kept.served.end(), r)) kept.unserved.push_back(r);
  return kept;
}

std::shared_ptr<const std::vector<PotentialSolution>> PotentialCache::get(const Problem& problem) {
  if (!listed_ || required_ != problem.task.required) {
    listed_ = std::make_shared<const std::vector<PotentialSolution>>(enumeratePotentialSolutions(problem));
    required_ = problem.task.required;
  }
  return listed_;
}

TeamSolution repairPlan(const Problem& after, const KeptPlan& kept, const Termination& termination,
                        PotentialCache* cache) {
  if (kept.unserved.empty()) return kept.solution;
  CaParams params;
  params.trials = 1;
  params.base = kept.solution;
  if (cache) params.potentials = cache->get(after);
  CaSolver ca(params);
  SolveResult r = ca.solve(after, termination);
  // CA keeps the base's robots served and adds what it can; an interrupted fill still
  // returns at least the kept part.
  if (isBetter(r.figures, computeFigures(after, kept.solution)) || r.figures.assigned.size() > kept.served.size())
    return std::move(r.solution);
  return kept.solution;
}

}  // namespace sbcorla
