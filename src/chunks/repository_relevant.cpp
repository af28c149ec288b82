// ChunkRepository::relevantTo: the chunks a team can play, found through the signature index.

#include <algorithm>
#include <set>
#include <unordered_map>

#include "repository_schema.hpp"
#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"

namespace sbcorla {

namespace {

/// Whether some robot's (sorted) schema names include every name of `needs` (sorted).
bool satisfiable(const std::vector<std::string>& needs, const std::vector<std::vector<std::string>>& robots) {
  return std::any_of(robots.begin(), robots.end(), [&](const std::vector<std::string>& has) {
    return std::includes(has.begin(), has.end(), needs.begin(), needs.end());
  });
}

}  // namespace

std::vector<FirstLevelChunk> ChunkRepository::relevantTo(
    const std::vector<std::string>& outputTypes, const std::vector<std::vector<std::string>>& robotSchemaSets) const {
  std::set<std::vector<std::string>> distinct;
  for (std::vector<std::string> names : robotSchemaSets) {
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    distinct.insert(std::move(names));
  }
  const std::vector<std::vector<std::string>> robots(distinct.begin(), distinct.end());
  const std::set<std::string> outputs(outputTypes.begin(), outputTypes.end());
  std::vector<FirstLevelChunk> out;
  if (!indexed()) {  // an older file opened read-only: every chunk's roles read from its body
    for (StoredChunk& s : queryStored()) {
      if (!outputs.contains(s.chunk.outputType)) continue;
      bool playable = true;
      for (std::size_t role = 0; role < s.chunk.robotCount() && playable; ++role)
        playable = satisfiable(roleNeeds(s.chunk, static_cast<ChunkRole>(role)), robots);
      if (playable) out.push_back(std::move(s.chunk));
    }
    return out;
  }
  // Each distinct signature tested once; then the roles of the signatures a robot satisfies
  // are counted per chunk: a chunk all of whose roles are counted is playable.
  std::vector<std::int64_t> usable;
  {
    SqliteStatement signatures(db_->handle(), "SELECT id, needs FROM signatures");
    while (signatures.step())
      if (satisfiable(repository_detail::needsFromText(signatures.text(1)), robots))
        usable.push_back(signatures.integer(0));
  }
  std::unordered_map<std::int64_t, std::int64_t> playableRoles;
  {
    SqliteStatement roles(db_->handle(), "SELECT chunk_id FROM chunk_roles WHERE signature_id = ?");
    for (const std::int64_t signature : usable) {
      roles.bind(1, signature);
      while (roles.step()) ++playableRoles[roles.integer(0)];
      roles.reset();
    }
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> candidates(playableRoles.begin(), playableRoles.end());
  std::sort(candidates.begin(), candidates.end());  // storage order
  SqliteStatement chunk(db_->handle(), "SELECT output_type, robots, body FROM chunks WHERE id = ?");
  for (const auto& [id, count] : candidates) {
    chunk.bind(1, id);
    // The body (column 2) is read only for a chunk that is returned.
    if (chunk.step() && chunk.integer(1) == count && outputs.contains(chunk.text(0)))
      out.push_back(chunkFromJson(nlohmann::json::parse(chunk.text(2))));
    chunk.reset();
  }
  return out;
}

std::vector<FirstLevelChunk> ChunkRepository::relevantTo(const Problem& problem) const {
  const Team& team = problem.team;
  std::vector<std::string> outputs;
  for (const TypeId t : problem.task.required) outputs.push_back(team.infoType(t).name);
  std::set<std::vector<std::string>> sets;  // robots of one type share one set: few distinct
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    std::vector<std::string> names;
    for (const SchemaId s : team.schemasOf(r)) names.push_back(team.schema(s).name);
    std::sort(names.begin(), names.end());
    sets.insert(std::move(names));
  }
  return relevantTo(outputs, {sets.begin(), sets.end()});
}

}  // namespace sbcorla
