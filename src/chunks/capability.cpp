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

std::vector<ChunkRole> playableRoles(const Team& team, RobotId robot, const FirstLevelChunk& chunk) {
  std::vector<ChunkRole> roles;
  if (!definitionsMatch(team, chunk)) return roles;
  for (std::size_t role = 0; role < chunk.robotCount(); ++role)
    if (canPlay(team, robot, chunk, static_cast<ChunkRole>(role))) roles.push_back(static_cast<ChunkRole>(role));
  return roles;
}

}  // namespace sbcorla
