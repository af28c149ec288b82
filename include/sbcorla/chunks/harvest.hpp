#pragma once
/// @file harvest.hpp
/// @brief Harvesting (Algorithm 4): every goal edge of a solution traced backwards into a
/// first-level chunk; identical chunks are returned once.

#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief The distinct first-level chunks of a valid solution, in order of first harvest
/// (goal edges in the solution's order). Throws std::invalid_argument when the solution is
/// not valid (a chunk of an invalid flow would teach a wrong thing).
std::vector<FirstLevelChunk> harvestChunks(const Problem& problem, const TeamSolution& solution);

/// @brief One goal edge of a solution: the robot it serves, the type it gives, the solution
/// nodes of its flow (ascending) and its first-level chunk.
struct GoalChunk {
  RobotId robot = kNoId;
  TypeId type = kNoId;
  std::vector<std::uint32_t> nodes;
  FirstLevelChunk chunk;
};

/// @brief The chunk of every goal edge of a valid solution, in the solution's edge order (a
/// chunk twice when two robots use the same one). Throws as harvestChunks does.
std::vector<GoalChunk> goalChunks(const Problem& problem, const TeamSolution& solution);

/// @brief The fingerprint of the definitions a set of schemas relies on (the schemas
/// themselves, their sensors, and the types they name), independent of schema order.
std::string definitionFingerprint(const Team& team, const std::vector<SchemaId>& schemas);
/// @brief One schema's part of a fingerprint: its name, kind, sensors and their costs,
/// inputs, output (or send and receive), cost and success.
std::string schemaDefinitionText(const Team& team, SchemaId schema);
/// @brief The fingerprint of the definitions' texts (schemaDefinitionText), in any order.
std::string fingerprintOfDefinitions(std::vector<std::string> texts);
/// @brief The same, of texts held elsewhere (no copies).
std::string fingerprintOfDefinitions(std::vector<std::string_view> texts);

}  // namespace sbcorla
