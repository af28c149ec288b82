#include "sbcorla/chunks/capability.hpp"

#include <algorithm>

#include "sbcorla/chunks/harvest.hpp"

namespace sbcorla {

std::vector<std::string> roleNeeds(const FirstLevelChunk& chunk, ChunkRole role) {
  std::vector<std::string> names;
  for (const ChunkNode& n : chunk.nodes)
    if (n.robot == role) names.push_back(n.schema);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string capabilitySignature(const FirstLevelChunk& chunk, ChunkRole role) {
  std::string text;
  for (const std::string& name : roleNeeds(chunk, role)) {
    if (!text.empty()) text += ',';
    text += name;
  }
  return text;
}

bool canPlay(const Team& team, RobotId robot, const FirstLevelChunk& chunk, ChunkRole role) {
  for (const ChunkNode& n : chunk.nodes) {
    if (n.robot != role) continue;
    const auto id = team.findSchema(n.schema);
    if (!id || !team.hasSchema(robot, *id)) return false;
  }
  return true;
}

bool definitionsMatch(const Team& team, const FirstLevelChunk& chunk) {
  std::vector<SchemaId> ids;
  for (const ChunkNode& n : chunk.nodes) {
    const auto id = team.findSchema(n.schema);
    if (!id) return false;
    ids.push_back(*id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return definitionFingerprint(team, ids) == chunk.fingerprint;
}

std::string schemaSetText(const FirstLevelChunk& chunk) {
  std::vector<std::string> names;
  for (const ChunkNode& n : chunk.nodes) names.push_back(n.schema);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ",") + name;
  return text;
}

bool DefinitionCheck::matches(const std::string& schemas, const std::string& fingerprint) {
  auto it = fingerprints_.find(schemas);
  if (it == fingerprints_.end()) {
    std::optional<std::string> value;
    std::vector<SchemaId> ids;
    bool known = !schemas.empty();
    for (std::size_t at = 0; known && at <= schemas.size();) {
      const std::size_t comma = std::min(schemas.find(',', at), schemas.size());
      const auto id = team_.findSchema(std::string_view(schemas).substr(at, comma - at));
      known = id.has_value();
      if (known) ids.push_back(*id);
      at = comma + 1;
    }
    if (known) {  // each schema's text is made once: many sets share schemas
      if (texts_.size() < team_.schemas().size()) texts_.resize(team_.schemas().size());  // before any view
      std::vector<std::string_view> texts;
      texts.reserve(ids.size());
      for (SchemaId id : ids) {
        if (texts_[id].empty()) texts_[id] = schemaDefinitionText(team_, id);
        texts.push_back(texts_[id]);
      }
      value = fingerprintOfDefinitions(std::move(texts));
    }
    it = fingerprints_.emplace(schemas, std::move(value)).first;
  }
  return it->second == fingerprint;
}

bool DefinitionCheck::matches(const FirstLevelChunk& chunk) { return matches(schemaSetText(chunk), chunk.fingerprint); }

std::vector<ChunkRole> playableRoles(const Team& team, RobotId robot, const FirstLevelChunk& chunk) {
  std::vector<ChunkRole> roles;
  if (!definitionsMatch(team, chunk)) return roles;
  for (std::size_t role = 0; role < chunk.robotCount(); ++role)
    if (canPlay(team, robot, chunk, static_cast<ChunkRole>(role))) roles.push_back(static_cast<ChunkRole>(role));
  return roles;
}

}  // namespace sbcorla
