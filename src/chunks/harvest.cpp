#include "sbcorla/chunks/harvest.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "chunk_graph.hpp"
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

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL, kFnvPrime = 1099511628211ULL;

std::string typeText(const Team& team, TypeId t) {
  const auto& ty = team.infoType(t);
  return ty.name + (ty.about == Subject::Other ? ":other" : ":self");
}

class Harvester {
 public:
  Harvester(const Problem& p, const TeamSolution& s)
      : team_(p.team), feeders_(s.nodes.size()), tracer_(p.team, s, feeders_, chunk_, "chunk") {
    for (const auto& e : s.edges)
      if (!e.to.isGoal()) feeders_[e.to.index].push_back({e.from.index, e.info});
  }

  FirstLevelChunk chunk(std::uint32_t source, RobotId receiver, TypeId type) {
    chunk_ = FirstLevelChunk{};
    tracer_.reset();
    tracer_.roleFor(receiver);
    const auto root = tracer_.visit(source);
    chunk_.edges.push_back({root, kChunkOutput, team_.infoType(type).name});
    chunk_.outputType = team_.infoType(type).name;
    tracer_.finish();
    return std::move(chunk_);
  }

  /// The solution nodes of the last chunk().
  [[nodiscard]] std::vector<std::uint32_t> nodes() const { return tracer_.visitedNodes(); }

 private:
  const Team& team_;
  ChunkGraphTracer::Feeders feeders_;
  FirstLevelChunk chunk_;
  ChunkGraphTracer tracer_;
};

}  // namespace

std::string schemaDefinitionText(const Team& team, SchemaId id) {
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
  return t;
}

std::string fingerprintOfDefinitions(std::vector<std::string> texts) {
  return fingerprintOfDefinitions(std::vector<std::string_view>(texts.begin(), texts.end()));
}

std::string fingerprintOfDefinitions(std::vector<std::string_view> texts) {
  // FNV-1a of the sorted texts, each followed by a newline, hashed in place: a search checks
  // hundreds of schema sets (C-100: 577 templates) and the copies were most of the time.
  std::sort(texts.begin(), texts.end());
  std::uint64_t h = kFnvOffset;
  for (const std::string_view text : texts) {
    for (const unsigned char c : text) h = (h ^ c) * kFnvPrime;
    h = (h ^ static_cast<unsigned char>('\n')) * kFnvPrime;
  }
  return fmt::format("{:016x}", h);
}

std::string definitionFingerprint(const Team& team, const std::vector<SchemaId>& schemas) {
  std::vector<std::string> parts;
  parts.reserve(schemas.size());
  for (SchemaId id : schemas) parts.push_back(schemaDefinitionText(team, id));
  return fingerprintOfDefinitions(std::move(parts));
}

namespace {
void requireValid(const Problem& problem, const TeamSolution& solution) {
  const auto report = validate(problem, solution);
  if (!report.valid())
    throw std::invalid_argument("cannot harvest an invalid solution: " + report.violations.front().message);
}
}  // namespace

std::vector<GoalChunk> goalChunks(const Problem& problem, const TeamSolution& solution) {
  requireValid(problem, solution);
  Harvester h(problem, solution);
  std::vector<GoalChunk> out;
  for (const auto& e : solution.edges) {
    if (!e.to.isGoal()) continue;
    GoalChunk g;
    g.robot = e.to.index;
    g.type = e.info;
    g.chunk = h.chunk(e.from.index, e.to.index, e.info);
    g.nodes = h.nodes();
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<FirstLevelChunk> harvestChunks(const Problem& problem, const TeamSolution& solution) {
  requireValid(problem, solution);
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
