#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla {

namespace {

bool isFingerprint(const std::string& f) {
  if (f.size() != 16) return false;
  for (const char ch : f)
    if (!((ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f'))) return false;
  return true;
}

}  // namespace

std::optional<std::string> chunkDefect(const FirstLevelChunk& c) {
  if (c.outputType.empty()) return "its output type is empty";
  if (c.robotTypes.empty()) return "it has no robot types";
  for (std::size_t r = 0; r < c.robotTypes.size(); ++r)
    if (c.robotTypes[r].empty()) return fmt::format("the robot type of role {} is empty", r);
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
      if (e.info != c.outputType)
        return fmt::format("its output edge gives {}, not its output type {}", e.info, c.outputType);
      ++outputs;
      continue;
    }
    if (e.to >= n) return fmt::format("an edge goes to node {}, which does not exist", e.to);
    if (e.to == e.from) return fmt::format("node {} feeds itself (a cycle)", e.from);
    into[e.from].push_back(e.to);
    ++feeds[e.to];
  }
  if (outputs != 1) return fmt::format("it must have one output edge, has {}", outputs);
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
  // Every node reaches the output: backwards from the node with the output edge.
  std::vector<bool> reaches(n, false);
  for (const ChunkEdge& e : c.edges)
    if (e.to == kChunkOutput) reaches[e.from] = true;
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (const std::size_t j : into[*it])
      if (reaches[j]) reaches[*it] = true;
  for (std::size_t i = 0; i < n; ++i)
    if (!reaches[i]) return fmt::format("node {} ({}) has no path to the output", i, c.nodes[i].schema);
  return std::nullopt;
}

}  // namespace sbcorla
