// addSolutionFlows: a valid solution's flows (the closure of each goal edge's provider),
// hash-consed into an existing FlowSet, so that starts from other solvers become columns.

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <tuple>

#include "sbcorla/exact/flow_enumeration.hpp"

namespace sbcorla {

std::vector<std::vector<int>> addSolutionFlows(FlowSet& fs, const Problem& problem, const TeamSolution& solution) {
  return std::move(addSolutionFlows(fs, problem, std::span<const TeamSolution>(&solution, 1)).front());
}

std::vector<std::vector<std::vector<int>>> addSolutionFlows(FlowSet& fs, const Problem& problem,
                                                            std::span<const TeamSolution> solutions) {
  const Team& team = problem.team;
  const auto& required = problem.task.required;
  if (fs.flows.size() != team.robotCount())
    fs.flows.assign(team.robotCount(), std::vector<std::vector<Flow>>(required.size()));

  std::map<std::tuple<RobotId, SchemaId, Role, RobotId>, std::uint32_t> instanceIds;
  for (std::uint32_t i = 0; i < fs.instances.size(); ++i) {
    const auto& s = fs.instances[i];
    instanceIds.emplace(std::make_tuple(s.robot, s.schema, s.role, s.about), i);
  }
  // The placed nodes of each instance (in CSR form: a large flow set has millions of them,
  // which a map of their keys takes a second to build), and those this call adds.
  const std::size_t known = fs.placed.size();
  std::vector<std::uint32_t> begin(fs.instances.size() + 1, 0), byInstance(known);
  for (std::uint32_t p = 0; p < known; ++p) ++begin[fs.placed[p].instance + 1];
  for (std::size_t i = 1; i < begin.size(); ++i) begin[i] += begin[i - 1];
  {
    std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
    for (std::uint32_t p = 0; p < known; ++p) byInstance[next[fs.placed[p].instance]++] = p;
  }
  std::map<std::vector<std::uint32_t>, std::uint32_t> addedPlaced;
  const auto findOrAddPlaced = [&](std::uint32_t instance, std::vector<std::uint32_t> feeds) {
    if (instance + 1 < begin.size())
      for (std::uint32_t k = begin[instance]; k < begin[instance + 1]; ++k)
        if (fs.placed[byInstance[k]].feeds == feeds) return byInstance[k];
    std::vector<std::uint32_t> key{instance};
    key.insert(key.end(), feeds.begin(), feeds.end());
    const auto [it, added] = addedPlaced.try_emplace(std::move(key), static_cast<std::uint32_t>(fs.placed.size()));
    if (added) fs.placed.push_back({instance, std::move(feeds)});
    return it->second;
  };
  std::vector<std::vector<std::vector<int>>> chosenOfEach;
  chosenOfEach.reserve(solutions.size());
  for (const TeamSolution& solution : solutions) {
    std::vector<std::vector<int>> chosen(team.robotCount(), std::vector<int>(required.size(), -1));
    std::vector<std::vector<const SolutionEdge*>> into(solution.nodes.size());
    for (const SolutionEdge& e : solution.edges)
      if (!e.to.isGoal() && e.to.index < solution.nodes.size()) into[e.to.index].push_back(&e);

    std::map<std::uint32_t, std::uint32_t> placedOfNode;
    // The placed node of solution node v (its instance with its feeds, recursively).
    const auto placedOf = [&](const auto& self, std::uint32_t v) -> std::optional<std::uint32_t> {
      if (const auto it = placedOfNode.find(v); it != placedOfNode.end()) return it->second;
      const SchemaInstance& inst = solution.nodes[v];
      std::vector<TypeId> inputs;
      if (inst.role == Role::Receive) {
        inputs.push_back(team.schema(inst.schema).send);
      } else {
        const auto in = team.inputsOf(inst.schema, inst.role);
        inputs.assign(in.begin(), in.end());
      }
      std::vector<const SolutionEdge*> edges = into[v];
      std::vector<std::uint32_t> feeds;
      for (TypeId t : inputs) {
        const auto e =
            std::find_if(edges.begin(), edges.end(), [&](const SolutionEdge* x) { return x && x->info == t; });
        if (e == edges.end() || (*e)->from.isGoal()) return std::nullopt;
        const auto feed = self(self, (*e)->from.index);
        if (!feed) return std::nullopt;
        feeds.push_back(*feed);
        *e = nullptr;
      }
      const auto [ii, addedInstance] =
          instanceIds.try_emplace(std::make_tuple(inst.robot, inst.schema, inst.role, inst.about),
                                  static_cast<std::uint32_t>(fs.instances.size()));
      if (addedInstance) fs.instances.push_back(inst);
      const std::uint32_t placed = findOrAddPlaced(ii->second, std::move(feeds));
      placedOfNode.emplace(v, placed);
      return placed;
    };

    for (const SolutionEdge& e : solution.edges) {
      if (!e.to.isGoal() || e.from.isGoal() || e.from.index >= solution.nodes.size()) continue;
      const RobotId r = e.to.index;
      const auto k = static_cast<std::size_t>(std::find(required.begin(), required.end(), e.info) - required.begin());
      if (r >= team.robotCount() || k == required.size()) continue;
      const auto root = placedOf(placedOf, e.from.index);
      if (!root) continue;
      Flow f;
      f.root = *root;
      std::vector<std::uint32_t> stack{*root};
      std::set<std::uint32_t> seen;
      while (!stack.empty()) {
        const std::uint32_t p = stack.back();
        stack.pop_back();
        if (!seen.insert(p).second) continue;
        for (std::uint32_t q : fs.placed[p].feeds) stack.push_back(q);
      }
      f.placed.assign(seen.begin(), seen.end());
      std::sort(f.placed.begin(), f.placed.end(),
                [&](std::uint32_t a, std::uint32_t b) { return fs.placed[a].instance < fs.placed[b].instance; });
      const bool oneEach = std::adjacent_find(f.placed.begin(), f.placed.end(), [&](std::uint32_t a, std::uint32_t b) {
                             return fs.placed[a].instance == fs.placed[b].instance;
                           }) == f.placed.end();
      if (!oneEach) continue;
      for (std::uint32_t p : f.placed) f.robots.push_back(fs.instances[fs.placed[p].instance].robot);
      std::sort(f.robots.begin(), f.robots.end());
      f.robots.erase(std::unique(f.robots.begin(), f.robots.end()), f.robots.end());
      f.cost = flowCost(fs, team, f);
      auto& flows = fs.flows[r][k];
      const auto same = std::find_if(flows.begin(), flows.end(), [&](const Flow& g) { return g.root == f.root; });
      chosen[r][k] = static_cast<int>(same - flows.begin());
      if (same == flows.end()) flows.push_back(std::move(f));
    }
    chosenOfEach.push_back(std::move(chosen));
  }
  return chosenOfEach;
}

}  // namespace sbcorla
