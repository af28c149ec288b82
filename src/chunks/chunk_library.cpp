#include "sbcorla/chunks/chunk_library.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <tuple>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/model/validator.hpp"

namespace sbcorla {

namespace {

// Cost first; among equal costs the higher posterior success (a chunk that fails in practice
// is tried after an equally cheap one that works), then fewer schemas, then fewer robots.
bool ranksBefore(double ca, double pa, std::size_t sa, std::size_t ra, double cb, double pb, std::size_t sb,
                 std::size_t rb) {
  if (ca != cb) return ca < cb;
  if (std::abs(pa - pb) > 1e-12) return pa > pb;
  return std::tie(sa, ra) < std::tie(sb, rb);
}

/// The team's definitions without robots: what a chunk is laid onto alone.
Team definitionsOf(const Team& team) {
  Team t;
  for (const Sensor& x : team.sensors()) t.addSensor(x);
  for (const InfoType& x : team.infoTypes()) t.addInfoType(x);
  for (const Schema& x : team.schemas()) t.addSchema(x);
  return t;
}

/// Whether the chunk, laid alone onto one robot per role (`players`), is a valid solution
/// serving its own robot. Its structure was checked already (chunkDefect); this finds what
/// only the team's definitions tell: an edge of a type its schemas do not produce or take,
/// an input not fed, a role on a schema without one, information about the wrong robot.
/// Limits are the team's business when the chunk is bound, not the chunk's.
bool fitsDefinitions(const Team& definitions, const Team& team, const FirstLevelChunk& c,
                     const std::vector<SchemaId>& ids, const std::vector<RobotId>& players) {
  Problem alone{definitions, {}};
  for (std::size_t role = 0; role < players.size(); ++role)
    alone.team.addRobot({"role" + std::to_string(role), team.robot(players[role]).sensors, {}, {}});
  const int roles = static_cast<int>(players.size());
  alone.team.setLimits({roles, roles});
  const auto output = team.findInfoType(c.outputType);
  if (!output) return false;
  alone.task.required = {*output};
  TeamSolution s;
  for (std::size_t n = 0; n < c.nodes.size(); ++n) {
    const ChunkNode& node = c.nodes[n];
    s.add({node.robot, ids[n], node.role, node.about == kChunkNoRole ? kNoId : RobotId{node.about}});
  }
  for (const ChunkEdge& e : c.edges) {
    const auto info = team.findInfoType(e.info);
    if (!info) return false;
    s.connect(NodeRef::instance(e.from), e.to == kChunkOutput ? NodeRef::goal(kChunkSelf) : NodeRef::instance(e.to),
              *info);
  }
  return validate(alone, s).valid();
}

}  // namespace

ChunkLibrary::ChunkLibrary(const Problem& problem, std::vector<FirstLevelChunk> candidates, ChunkLibraryLimits limits,
                           const ChunkRanking& ranking) {
  const Team& team = problem.team;
  std::vector<RobotId> representative;  // one robot per type: robots of a type have the same schemas
  for (RobotId r = 0; r < team.robotCount(); ++r)
    if (std::find(types_.begin(), types_.end(), team.robot(r).type) == types_.end()) {
      types_.push_back(team.robot(r).type);
      representative.push_back(r);
    }
  std::set<std::string> required;
  for (TypeId t : problem.task.required) required.insert(team.infoType(t).name);

  Team definitions;  // built for the first chunk that needs it
  for (FirstLevelChunk& c : candidates) {
    if (chunkDefect(c)) {  // the searches below rely on what harvesting guarantees
      ++rejected_;
      ++rejectedMalformed_;
      continue;
    }
    bool ok = required.count(c.outputType) != 0;
    std::vector<SchemaId> ids;
    for (const ChunkNode& n : c.nodes) {
      const auto id = ok ? team.findSchema(n.schema) : std::nullopt;
      if (!id) {
        ok = false;
        break;
      }
      ids.push_back(*id);
    }
    std::vector<std::vector<std::uint32_t>> roles(c.robotCount());
    bool substitutes = false;
    for (std::size_t role = 0; ok && role < roles.size(); ++role) {
      for (std::uint32_t ti = 0; ti < types_.size(); ++ti)
        if (canPlay(team, representative[ti], c, static_cast<ChunkRole>(role))) roles[role].push_back(ti);
      // The chunk's own type first: the binding the chunk was harvested with is tried first.
      const auto own = std::find_if(roles[role].begin(), roles[role].end(),
                                    [&](std::uint32_t ti) { return types_[ti] == c.robotTypes[role]; });
      if (own != roles[role].end())
        std::rotate(roles[role].begin(), own, own + 1);
      else
        substitutes = true;
      ok = !roles[role].empty();
    }
    if (!ok) {
      ++rejected_;
      continue;
    }
    std::vector<SchemaId> distinct = ids;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (definitionFingerprint(team, distinct) != c.fingerprint) {
      ++rejected_;
      ++rejectedDefinitions_;
      continue;
    }
    if (definitions.schemas().empty()) definitions = definitionsOf(team);
    std::vector<RobotId> players;
    for (const auto& played : roles) players.push_back(representative[played.front()]);
    if (!fitsDefinitions(definitions, team, c, ids, players)) {  // a foreign writer's, or a mutated file's
      ++rejected_;
      ++rejectedMalformed_;
      continue;
    }
    double declared = 1;
    for (SchemaId id : ids) declared *= team.schema(id).success;
    const auto record = ranking.records.find(c.key());
    const bool hasRecord = record != ranking.records.end() && record->second.trials > 0;
    const double posterior = hasRecord ? chunkPosterior(declared, record->second, ranking.priorStrength) : declared;
    // Only a record rules a chunk out here: without one, the assembler judges the flow with
    // the robots' current estimates when it binds it.
    if (hasRecord && problem.task.minSuccess && posterior < *problem.task.minSuccess - 1e-12) {
      ++rejected_;
      ++rejectedByRecord_;
      continue;
    }
    if (substitutes) ++substituted_;
    posterior_.push_back(posterior);
    relevant_.push_back(std::move(c));
    schemaIds_.push_back(std::move(ids));
    playedBy_.push_back(std::move(roles));
  }

  const auto chunkLess = [&](std::size_t a, std::size_t b) {
    const FirstLevelChunk& x = relevant_[a];
    const FirstLevelChunk& y = relevant_[b];
    if (ranksBefore(x.cost, posterior_[a], x.schemaCount(), x.robotCount(), y.cost, posterior_[b], y.schemaCount(),
                    y.robotCount()))
      return true;
    if (ranksBefore(y.cost, posterior_[b], y.schemaCount(), y.robotCount(), x.cost, posterior_[a], x.schemaCount(),
                    x.robotCount()))
      return false;
    return x.key() < y.key();  // a total order, independent of the repository's row order
  };

  byType_.resize(types_.size());
  for (std::size_t ti = 0; ti < types_.size(); ++ti) {
    const std::string& type = types_[ti];
    std::vector<std::vector<std::size_t>> lists;
    CoverageGap gap{type, {}, {}};
    for (TypeId t : problem.task.required) {
      std::vector<std::size_t> list;
      for (std::size_t i = 0; i < relevant_.size(); ++i)
        if (relevant_[i].outputType == team.infoType(t).name &&
            std::find(playedBy_[i][kChunkSelf].begin(), playedBy_[i][kChunkSelf].end(), ti) !=
                playedBy_[i][kChunkSelf].end())
          list.push_back(i);
      std::sort(list.begin(), list.end(), chunkLess);
      if (list.size() > limits.perTypeAndOutput) list.resize(limits.perTypeAndOutput);
      if (list.empty()) gap.missingTypes.push_back(team.infoType(t).name);
      lists.push_back(std::move(list));
    }
    if (!gap.missingTypes.empty()) {
      for (RobotId r = 0; r < team.robotCount(); ++r)
        if (team.robot(r).type == type) gap.robots.push_back(r);
      gaps_.push_back(std::move(gap));
      continue;
    }
    // Combinations in ascending order of the sum of their parts' costs (best-first over
    // the ranked lists), each merged and measured; the merged cost is at most that sum.
    auto& out = byType_[ti];
    using Combo = std::vector<std::size_t>;
    const auto sumCost = [&](const Combo& at) {
      double sum = 0;
      for (std::size_t k = 0; k < at.size(); ++k) sum += relevant_[lists[k][at[k]]].cost;
      return sum;
    };
    std::set<std::pair<double, Combo>> frontier{{sumCost(Combo(lists.size(), 0)), Combo(lists.size(), 0)}};
    std::set<Combo> seen{Combo(lists.size(), 0)};
    while (!frontier.empty() && out.size() < limits.perRobotType) {
      const Combo at = frontier.begin()->second;
      frontier.erase(frontier.begin());
      for (std::size_t k = 0; k < at.size(); ++k) {
        Combo next = at;
        if (++next[k] < lists[k].size() && seen.insert(next).second) frontier.emplace(sumCost(next), next);
      }
      SecondLevelChunk s{type, {}, 0, 0, 1, 1};
      // Merged node key: (schema, role, robot role, about role) with helpers numbered per part.
      std::set<std::tuple<SchemaId, Role, std::size_t, std::size_t>> nodes;
      std::set<std::pair<std::size_t, SensorId>> sensors;
      std::size_t helperBase = 0;
      for (std::size_t k = 0; k < lists.size(); ++k) {
        const std::size_t ci = lists[k][at[k]];
        s.parts.push_back(ci);
        s.success *= posterior_[ci];
        const FirstLevelChunk& c = relevant_[ci];
        const auto global = [&](ChunkRole role) -> std::size_t {
          if (role == kChunkNoRole) return SIZE_MAX;
          return role == kChunkSelf ? 0 : helperBase + role;
        };
        for (std::size_t n = 0; n < c.nodes.size(); ++n) {
          const SchemaId id = schemaIds_[ci][n];
          const auto robotRole = global(c.nodes[n].robot);
          if (nodes.insert({id, c.nodes[n].role, robotRole, global(c.nodes[n].about)}).second) {
            s.cost += team.schema(id).cost;
            for (SensorId x : team.schema(id).sensors)
              if (sensors.insert({robotRole, x}).second) s.cost += team.sensor(x).cost;
          }
        }
        helperBase += c.robotCount() - 1;
      }
      s.schemas = nodes.size();
      s.robots = 1 + helperBase;
      out.push_back(std::move(s));
    }
    std::stable_sort(out.begin(), out.end(), [](const SecondLevelChunk& a, const SecondLevelChunk& b) {
      return ranksBefore(a.cost, a.success, a.schemas, a.robots, b.cost, b.success, b.schemas, b.robots);
    });
  }
}

const std::vector<SecondLevelChunk>& ChunkLibrary::forType(const std::string& robotType) const {
  static const std::vector<SecondLevelChunk> none;
  const auto it = std::find(types_.begin(), types_.end(), robotType);
  return it == types_.end() ? none : byType_[static_cast<std::size_t>(it - types_.begin())];
}

std::size_t ChunkLibrary::secondLevelCount() const {
  std::size_t n = 0;
  for (const auto& list : byType_) n += list.size();
  return n;
}

}  // namespace sbcorla
