#include "sbcorla/chunks/chunk_assembler.hpp"

#include "sbcorla/model/growing_solution.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <optional>
#include <unordered_map>

namespace sbcorla {

namespace {

struct InstanceKey {
  RobotId robot;
  SchemaId schema;
  Role role;
  RobotId about;
  friend bool operator==(const InstanceKey&, const InstanceKey&) = default;
};

struct KeyHash {
  std::size_t operator()(const InstanceKey& k) const {
    std::uint64_t h = (std::uint64_t{k.robot} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{k.schema} << 20) ^
                      (std::uint64_t{k.about} * 0xC2B2AE3D27D4EB4Full) ^ static_cast<std::uint64_t>(k.role);
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

struct ChunkAssembler::Impl {
  const Problem& problem;
  const Team& team;
  const ChunkLibrary& library;
  std::vector<std::vector<RobotId>> robotsOfType;  // by index into library.types()

  GrowingSolution<InstanceKey, KeyHash> grown;
  std::unordered_map<std::uint64_t, std::uint32_t> sensorUsers;  // (robot, sensor) -> nodes using it

  Impl(const Problem& p, const ChunkLibrary& l) : problem(p), team(p.team), library(l) {
    robotsOfType.resize(library.types().size());
    const auto& types = library.types();
    for (RobotId r = 0; r < team.robotCount(); ++r)
      robotsOfType[static_cast<std::size_t>(std::find(types.begin(), types.end(), team.robot(r).type) - types.begin())]
          .push_back(r);
    grown.reset(team.robotCount(), team.limits().maxHelp);
  }

  using Checkpoint = GrowingSolution<InstanceKey, KeyHash>::Checkpoint;
  [[nodiscard]] const TeamSolution& solution() const { return grown.solution(); }
  Checkpoint mark() const { return grown.mark(); }
  void rollback(const Checkpoint& cp) { grown.rollback(cp); }

  /// Instantiates the chunk's output node (and what it needs) with roles bound to robots.
  std::optional<std::uint32_t> instantiate(std::size_t ci, const std::vector<RobotId>& binding) {
    const FirstLevelChunk& c = library.relevant()[ci];
    const auto& ids = library.schemaIds(ci);
    std::vector<std::vector<const ChunkEdge*>> feeders(c.nodes.size());
    std::uint16_t output = kChunkOutput;
    for (const ChunkEdge& e : c.edges) {
      if (e.to == kChunkOutput)
        output = e.from;
      else
        feeders[e.to].push_back(&e);
    }
    if (output == kChunkOutput) return std::nullopt;
    std::vector<std::uint32_t> made(c.nodes.size(), kNoId);
    // Post-order over the chunk DAG: a node is created after its feeders, and an instance
    // that already exists is reused as it is (its inputs are fed already).
    const auto make = [&](const auto& self, std::uint16_t n) -> std::optional<std::uint32_t> {
      if (made[n] != kNoId) return made[n];
      const ChunkNode& node = c.nodes[n];
      const InstanceKey key{binding[node.robot], ids[n], node.role,
                            node.about == kChunkNoRole ? kNoId : binding[node.about]};
      if (!team.hasSchema(key.robot, key.schema)) return std::nullopt;
      if (const auto existing = grown.find(key)) return made[n] = *existing;
      std::vector<std::pair<std::uint32_t, TypeId>> fed;
      for (const ChunkEdge* e : feeders[n]) {
        const auto from = self(self, e->from);
        const auto type = team.findInfoType(e->info);
        if (!from || !type) return std::nullopt;
        fed.emplace_back(*from, *type);
      }
      if (node.role == Role::Receive &&
          (fed.size() != 1 || !grown.links().allow(solution().nodes[fed[0].first].robot, key.robot)))
        return std::nullopt;
      return made[n] = grown.add(key, {key.robot, key.schema, key.role, key.about}, fed);
    };
    return make(make, output);
  }

  /// What the nodes added since `cp` cost: their schemas, and each (robot, sensor) that no
  /// earlier node of that robot already pays for.
  double costSince(const Checkpoint& cp) const {
    double cost = 0;
    std::vector<std::pair<RobotId, SensorId>> paid;
    for (std::size_t i = cp.nodes; i < solution().nodes.size(); ++i) {
      const SchemaInstance& n = solution().nodes[i];
      cost += team.schema(n.schema).cost;
      for (SensorId x : team.schema(n.schema).sensors) {
        const std::pair key{n.robot, x};
        if (std::find(paid.begin(), paid.end(), key) != paid.end()) continue;
        paid.push_back(key);
        const auto& users = sensorUsers.find((std::uint64_t{n.robot} << 32) | x);
        if (users == sensorUsers.end() || users->second == 0) cost += team.sensor(x).cost;
      }
    }
    return cost;
  }

  void countSensors(std::size_t from, int delta) {
    const auto& nodes = solution().nodes;
    for (std::size_t i = from; i < nodes.size(); ++i)
      for (SensorId x : team.schema(nodes[i].schema).sensors)
        sensorUsers[(std::uint64_t{nodes[i].robot} << 32) | x] += delta;
  }

  /// Binds the chunk's helper roles (depth-first over candidates: helpers this robot
  /// already uses, then robots already in the solution, then the rest, each group by
  /// fewest robots helped, then id), instantiates each binding, and keeps the one that adds
  /// the least cost and keeps the sub-team within MSS.
  std::optional<std::uint32_t> bindPart(RobotId robot, std::size_t ci, std::vector<RobotId>& helpers,
                                        std::vector<RobotId>& subteam, std::size_t maxBindings) {
    const FirstLevelChunk& c = library.relevant()[ci];
    std::vector<RobotId> binding(c.robotCount(), kNoId), best;
    binding[kChunkSelf] = robot;
    double bestCost = 0;
    std::size_t tried = 0;
    std::vector<char> present(team.robotCount(), 0);
    for (const SchemaInstance& n : solution().nodes) present[n.robot] = 1;
    const auto choose = [&](const auto& self, std::size_t role) -> bool {  // true: stop
      if (role == binding.size()) {
        const Checkpoint cp = mark();
        if (const auto out = instantiate(ci, binding)) {
          const double cost = costSince(cp);
          const bool fits =
              robotUnion(subteam, grown.upstream(*out)).size() <= static_cast<std::size_t>(team.limits().maxSubteam);
          if (fits && (best.empty() || cost < bestCost)) {
            best = binding;
            bestCost = cost;
          }
        }
        rollback(cp);
        return ++tried >= maxBindings || (!best.empty() && bestCost == 0);
      }
      // Every robot that can play the role, the chunk's own type first (capability.hpp).
      std::vector<RobotId> candidates;
      for (std::uint32_t ti : library.playedBy(ci, static_cast<ChunkRole>(role)))
        candidates.insert(candidates.end(), robotsOfType[ti].begin(), robotsOfType[ti].end());
      const auto group = [&](RobotId h) {
        if (std::find(helpers.begin(), helpers.end(), h) != helpers.end()) return 0;
        return present[h] ? 1 : 2;
      };
      std::stable_sort(candidates.begin(), candidates.end(), [&](RobotId a, RobotId b) {
        if (group(a) != group(b)) return group(a) < group(b);
        return grown.links().helped(a) < grown.links().helped(b);
      });
      for (RobotId h : candidates) {
        if (std::find(binding.begin(), binding.begin() + static_cast<std::ptrdiff_t>(role), h) !=
            binding.begin() + static_cast<std::ptrdiff_t>(role))
          continue;  // roles of one chunk are distinct robots
        binding[role] = h;
        if (self(self, role + 1)) return true;
      }
      binding[role] = kNoId;
      return false;
    };
    choose(choose, 1);
    if (best.empty()) return std::nullopt;
    const std::size_t before = solution().nodes.size();
    const auto out = instantiate(ci, best);  // deterministic: the same as when it was measured
    if (!out) return std::nullopt;
    countSensors(before, +1);
    subteam = robotUnion(subteam, grown.upstream(*out));
    for (std::size_t role = 1; role < best.size(); ++role)
      if (std::find(helpers.begin(), helpers.end(), best[role]) == helpers.end()) helpers.push_back(best[role]);
    return out;
  }

  bool assign(RobotId robot, const SecondLevelChunk& chunk, std::size_t maxBindings) {
    const Checkpoint cp = mark();
    std::vector<RobotId> helpers, subteam{robot};
    std::vector<std::pair<std::uint32_t, TypeId>> outputs;
    for (std::size_t k = 0; k < chunk.parts.size(); ++k) {
      const auto out = bindPart(robot, chunk.parts[k], helpers, subteam, maxBindings);
      if (!out) {
        countSensors(cp.nodes, -1);
        rollback(cp);
        return false;
      }
      outputs.emplace_back(*out, problem.task.required[k]);
    }
    if (!reliableEnough(outputs)) {
      countSensors(cp.nodes, -1);
      rollback(cp);
      return false;
    }
    for (const auto& [inst, type] : outputs) grown.connectGoal(inst, robot, type);
    return true;
  }

  /// The task's min_success holds for the closure of these outputs under the problem's
  /// estimates: a chunk that fails in practice is refused where it would serve too rarely.
  [[nodiscard]] bool reliableEnough(const std::vector<std::pair<std::uint32_t, TypeId>>& outputs) const {
    if (!problem.task.minSuccess) return true;
    const TeamSolution& s = solution();
    std::vector<std::vector<std::uint32_t>> feeders(s.nodes.size());
    for (const SolutionEdge& e : s.edges)
      if (!e.to.isGoal()) feeders[e.to.index].push_back(e.from.index);
    std::vector<bool> seen(s.nodes.size(), false);
    std::vector<std::uint32_t> stack;
    for (const auto& [inst, type] : outputs) stack.push_back(inst);
    double p = 1.0;
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      if (seen[v]) continue;
      seen[v] = true;
      p *= problem.estimates.of(team, s.nodes[v].robot, s.nodes[v].schema);
      for (auto u : feeders[v]) stack.push_back(u);
    }
    return p >= *problem.task.minSuccess - 1e-12;
  }
};

ChunkAssembler::ChunkAssembler(const Problem& problem, const ChunkLibrary& library)
    : impl_(std::make_unique<Impl>(problem, library)) {}
ChunkAssembler::~ChunkAssembler() = default;

void ChunkAssembler::reset() {
  Impl& s = *impl_;
  s.grown.reset(s.team.robotCount(), s.team.limits().maxHelp);
  s.sensorUsers.clear();
}

bool ChunkAssembler::assign(RobotId robot, const SecondLevelChunk& chunk, std::size_t maxBindings) {
  return impl_->assign(robot, chunk, maxBindings);
}

const TeamSolution& ChunkAssembler::solution() const { return impl_->solution(); }

}  // namespace sbcorla
