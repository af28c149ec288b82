#include "sbcorla/chunks/harvest.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/model/validator.hpp"

namespace sbcorla {

std::string FirstLevelChunk::key() const {
  std::string k = outputType + "|";
  for (const auto& t : robotTypes) k += t + ",";
  k += "|";
  for (const auto& n : nodes)
    k += fmt::format("{}/{}/{}/{};", n.schema, static_cast<int>(n.role), static_cast<int>(n.robot),
                     static_cast<int>(n.about));
  k += "|";
  // Edges in a canonical order: the same chunk written in any edge order has one key.
  std::vector<std::string> parts;
  for (const auto& e : edges) parts.push_back(fmt::format("{}>{}:{};", e.from, e.to, e.info));
  std::sort(parts.begin(), parts.end());
  for (const auto& part : parts) k += part;
  return k + "|" + fingerprint;
}

namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string typeText(const Team& team, TypeId t) {
  const auto& ty = team.infoType(t);
  return ty.name + (ty.about == Subject::Other ? ":other" : ":self");
}

class Harvester {
 public:
  Harvester(const Problem& p, const TeamSolution& s) : team_(p.team), sol_(s), feeders_(s.nodes.size()) {
    for (const auto& e : s.edges)
      if (!e.to.isGoal()) feeders_[e.to.index].push_back({e.from.index, e.info});
  }

  FirstLevelChunk chunk(std::uint32_t source, RobotId receiver, TypeId type) {
    chunk_ = FirstLevelChunk{};
    roleOf_.clear();
    index_.clear();
    schemas_.clear();
    roleFor(receiver);
    const auto root = visit(source);
    chunk_.edges.push_back({root, kChunkOutput, team_.infoType(type).name});
    chunk_.outputType = team_.infoType(type).name;
    std::set<std::pair<ChunkRole, SensorId>> sensors;
    for (const auto& [node, idx] : index_) {
      const Schema& s = team_.schema(sol_.nodes[node].schema);
      chunk_.cost += s.cost;
      for (SensorId x : s.sensors) sensors.insert({chunk_.nodes[idx].robot, x});
    }
    for (const auto& [role, x] : sensors) chunk_.cost += team_.sensor(x).cost;
    std::vector<SchemaId> used(schemas_.begin(), schemas_.end());
    chunk_.fingerprint = definitionFingerprint(team_, used);
    return std::move(chunk_);
  }

 private:
  ChunkRole roleFor(RobotId r) {
    auto it = roleOf_.find(r);
    if (it != roleOf_.end()) return it->second;
    if (roleOf_.size() >= kChunkNoRole) throw std::invalid_argument("chunk involves too many robots");
    const auto role = static_cast<ChunkRole>(roleOf_.size());
    roleOf_.emplace(r, role);
    chunk_.robotTypes.push_back(team_.robot(r).type);
    return role;
  }

  /// Preorder from the goal edge backwards; inputs in the schema's order, so the chunk is
  /// the same whatever the node ids or edge order of the solution.
  std::uint16_t visit(std::uint32_t v) {
    if (auto it = index_.find(v); it != index_.end()) return it->second;
    const SchemaInstance& n = sol_.nodes[v];
    ChunkNode c;
    c.schema = team_.schema(n.schema).name;
    c.role = n.role;
    c.robot = roleFor(n.robot);
    if (n.about != kNoId) c.about = roleFor(n.about);
    const auto idx = static_cast<std::uint16_t>(chunk_.nodes.size());
    chunk_.nodes.push_back(c);
    index_.emplace(v, idx);
    schemas_.insert(n.schema);
    const auto& feeds = feeders_[v];
    if (n.role == Role::Receive) {
      const auto& [from, info] = feeds.front();  // exactly one link (valid solution)
      chunk_.edges.push_back({visit(from), idx, team_.infoType(info).name});
      return idx;
    }
    for (TypeId in : team_.inputsOf(n.schema, n.role)) {
      auto f = std::find_if(feeds.begin(), feeds.end(), [&](const auto& e) { return e.second == in; });
      const auto child = visit(f->first);
      chunk_.edges.push_back({child, idx, team_.infoType(in).name});
    }
    return idx;
  }

  const Team& team_;
  const TeamSolution& sol_;
  std::vector<std::vector<std::pair<std::uint32_t, TypeId>>> feeders_;
  FirstLevelChunk chunk_;
  std::map<RobotId, ChunkRole> roleOf_;
  std::map<std::uint32_t, std::uint16_t> index_;
  std::set<SchemaId> schemas_;
};

}  // namespace

std::string definitionFingerprint(const Team& team, const std::vector<SchemaId>& schemas) {
  std::vector<std::string> parts;
  for (SchemaId id : schemas) {
    const Schema& s = team.schema(id);
    std::string t = s.name + "|" + std::string(kindName(s.kind)) + "|";
    for (SensorId x : s.sensors) t += fmt::format("{}={:.17g},", team.sensor(x).name, team.sensor(x).cost);
    t += "|";
    for (TypeId in : s.inputs) t += typeText(team, in) + ",";
    if (s.isCommunication())
      t += "|" + typeText(team, s.send) + ">" + typeText(team, s.receive);
    else
      t += "|" + typeText(team, s.output);
    t += fmt::format("|{:.17g}|{:.17g}", s.cost, s.success);
    parts.push_back(std::move(t));
  }
  std::sort(parts.begin(), parts.end());
  std::string all;
  for (const auto& p : parts) all += p + "\n";
  return fmt::format("{:016x}", fnv1a(all));
}

std::vector<FirstLevelChunk> harvestChunks(const Problem& problem, const TeamSolution& solution) {
  const auto report = validate(problem, solution);
  if (!report.valid())
    throw std::invalid_argument("cannot harvest an invalid solution: " + report.violations.front().message);
  Harvester h(problem, solution);
  std::vector<FirstLevelChunk> out;
  std::set<std::string> seen;
  for (const auto& e : solution.edges) {
    if (!e.to.isGoal()) continue;
    FirstLevelChunk c = h.chunk(e.from.index, e.to.index, e.info);
    if (seen.insert(c.key()).second) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace sbcorla
