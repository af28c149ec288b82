#include "sbcorla/chunks/capability.hpp"

#include <algorithm>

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

}  // namespace sbcorla
