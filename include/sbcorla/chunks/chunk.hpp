#pragma once
/// @file chunk.hpp
/// @brief First-level chunks (spec section 5): the part of a solution that gives one robot
/// one information type, in robot-independent form (robot types and roles, never ids).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/model/roles.hpp"
#include "sbcorla/model/schema.hpp"

namespace sbcorla {

/// @brief Roles inside a chunk (model/roles.hpp): 0 is the robot that gets the output, 1..
/// the helpers, numbered by first appearance in the canonical traversal.
using ChunkRole = RoleIndex;
inline constexpr ChunkRole kChunkSelf = kSelfRole;
inline constexpr ChunkRole kChunkNoRole = kNoRole;

struct ChunkNode {
  std::string schema;      ///< schema name (definitions are pinned by the fingerprint)
  Role role = Role::None;  ///< send/receive for communication schemas
  ChunkRole robot = kChunkSelf;
  ChunkRole about = kChunkNoRole;  ///< partner role of a relational instance
};

/// @brief An edge between chunk nodes; `to == kChunkOutput` is the edge to the goal.
struct ChunkEdge {
  std::uint16_t from = 0, to = 0;
  std::string info;
};
inline constexpr std::uint16_t kChunkOutput = 0xFFFF;

/// @brief A first-level chunk. Nodes are in canonical order (the traversal from the goal
/// edge backwards, inputs in the schema's input order), so equal chunks are equal field by
/// field and have the same key.
struct FirstLevelChunk {
  std::string outputType;
  std::vector<std::string> robotTypes;  ///< robot type of each role; [0] receives the output
  std::vector<ChunkNode> nodes;
  std::vector<ChunkEdge> edges;
  double cost = 0;          ///< node costs plus each (role, sensor) once
  std::string fingerprint;  ///< of the definitions of the schemas, sensors and types it uses

  [[nodiscard]] const std::string& receiverType() const { return robotTypes.front(); }
  [[nodiscard]] std::size_t schemaCount() const { return nodes.size(); }
  [[nodiscard]] std::size_t robotCount() const { return robotTypes.size(); }
  /// @brief A canonical text of everything above but the cost: equal keys, same chunk.
  [[nodiscard]] std::string key() const;
};

/// @brief The rule `c` breaks, as a message, or nullopt for a chunk harvesting could have
/// made: names (output type, schemas, edge types) not empty (a robot type may be: a robot
/// without sensors or type label has the type ""); cost finite and
/// >= 0; a fingerprint of 16 lower-case hex digits; at least one node; edges between nodes
/// that exist, none from a node to itself, no cycle; one edge to the output, of the output
/// type; every node on a path to the output. Every reader of chunks (JSON, the text format,
/// a repository's rows) refuses a chunk that breaks one: the searches assume them.
std::optional<std::string> chunkDefect(const FirstLevelChunk& c);

}  // namespace sbcorla
