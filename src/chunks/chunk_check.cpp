// The rules a stored or imported chunk must satisfy (chunkDefect, coalitionDefect): what
// harvesting guarantees and the searches rely on.

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/coalition.hpp"

namespace sbcorla {

namespace {

bool isFingerprint(const std::string& f) {
  if (f.size() != 16) return false;
  for (const char ch : f)
    if (!((ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f'))) return false;
  return true;
}

/// The rules of the graph both kinds share: names (robot types apart), cost, fingerprint,
/// nodes and their roles, edges between nodes that exist, none from a node to itself, no
/// cycle, and every node on a path to a sink. `sinks` are the nodes whose output leaves the graph besides the output
/// edges (a template's goals); with `outputEdge`, exactly one edge goes to the output
/// (kChunkOutput), of the output type, and its source is a sink; without, none may.
std::optional<std::string> graphDefect(const FirstLevelChunk& c, bool outputEdge, std::vector<std::size_t> sinks) {
  // A role's robot type may be empty: a robot without sensors and without a type label has
  // the canonical type "" (team.hpp), and harvesting gives it a role when it is a partner.
  if (c.robotTypes.empty()) return "it has no robot types";
  if (!std::isfinite(c.cost) || c.cost < 0) return fmt::format("its cost must be finite and >= 0, got {}", c.cost);
  if (!isFingerprint(c.fingerprint))
    return fmt::format("its fingerprint must be 16 lower-case hex digits, got '{}'", c.fingerprint);
  if (c.nodes.empty()) return "it has no nodes";
  const std::size_t n = c.nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (c.nodes[i].schema.empty()) return fmt::format("node {} has an empty schema name", i);
    if (c.nodes[i].robot >= c.robotTypes.size()) return fmt::format("node {} has a role beyond its robot types", i);
    if (c.nodes[i].about != kChunkNoRole && c.nodes[i].about >= c.robotTypes.size())
      return fmt::format("node {} is about a role beyond its robot types", i);
  }
  std::size_t outputs = 0;
  std::vector<std::vector<std::size_t>> into(n);  // the nodes each node feeds
  std::vector<std::size_t> feeds(n, 0);           // how many edges go into each node
  for (const ChunkEdge& e : c.edges) {
    if (e.info.empty()) return fmt::format("an edge from node {} has an empty type", e.from);
    if (e.from >= n) return fmt::format("an edge leaves node {}, which does not exist", e.from);
    if (e.to == kChunkOutput) {
      if (!outputEdge)
        return fmt::format(
            "an edge goes from node {} to a chunk's output, which a coalition template has not (its "
            "outputs are its goals)",
            e.from);
      if (e.info != c.outputType)
        return fmt::format("its output edge gives {}, not its output type {}", e.info, c.outputType);
      ++outputs;
      sinks.push_back(e.from);
      continue;
    }
    if (e.to >= n) return fmt::format("an edge goes to node {}, which does not exist", e.to);
    if (e.to == e.from) return fmt::format("node {} feeds itself (a cycle)", e.from);
    into[e.from].push_back(e.to);
    ++feeds[e.to];
  }
  if (outputEdge && outputs != 1) return fmt::format("it must have one output edge, has {}", outputs);
  // Kahn's order: every node taken once its feeders are; a node never taken is on a cycle.
  std::vector<std::size_t> ready, order;
  for (std::size_t i = 0; i < n; ++i)
    if (feeds[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    const std::size_t i = ready.back();
    ready.pop_back();
    order.push_back(i);
    for (const std::size_t j : into[i])
      if (--feeds[j] == 0) ready.push_back(j);
  }
  if (order.size() != n) {
    for (std::size_t i = 0; i < n; ++i)
      if (feeds[i] > 0) return fmt::format("its edges form a cycle through node {}", i);
  }
  // Every node reaches a sink: backwards from the sinks.
  std::vector<bool> reaches(n, false);
  for (const std::size_t s : sinks) reaches[s] = true;
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (const std::size_t j : into[*it])
      if (reaches[j]) reaches[*it] = true;
  for (std::size_t i = 0; i < n; ++i)
    if (!reaches[i])
      return fmt::format("node {} ({}) has no path to {}", i, c.nodes[i].schema, outputEdge ? "the output" : "a goal");
  return std::nullopt;
}

}  // namespace

std::optional<std::string> chunkDefect(const FirstLevelChunk& c) {
  if (c.outputType.empty()) return "its output type is empty";
  return graphDefect(c, true, {});
}

std::optional<std::string> coalitionDefect(const CoalitionTemplate& t) {
  const FirstLevelChunk& g = t.graph;
  if (!g.outputType.empty()) return fmt::format("a coalition template has no output type, got '{}'", g.outputType);
  if (t.goals.empty()) return "it gives no role anything (no goals)";
  std::vector<std::size_t> sinks;
  std::set<std::pair<ChunkRole, std::string>> given;
  for (std::size_t k = 0; k < t.goals.size(); ++k) {
    const CoalitionGoal& goal = t.goals[k];
    if (goal.info.empty()) return fmt::format("goal {} has an empty type", k);
    if (goal.node >= g.nodes.size())
      return fmt::format("goal {} comes from node {}, which does not exist", k, goal.node);
    if (goal.robot >= g.robotCount())
      return fmt::format("goal {} goes to role {}, beyond its robot types", k, goal.robot);
    if (g.nodes[goal.node].robot != goal.robot)  // as the validator's goal edges, which never cross robots
      return fmt::format("goal {} crosses roles: node {} is on role {}, the goal is role {}'s", k, goal.node,
                         g.nodes[goal.node].robot, goal.robot);
    if (!given.emplace(goal.robot, goal.info).second)
      return fmt::format("role {} gets {} twice (goals must be one per role and type)", goal.robot, goal.info);
    sinks.push_back(goal.node);
  }
  return graphDefect(g, false, std::move(sinks));
}

}  // namespace sbcorla
