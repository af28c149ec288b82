#pragma once
/// @file capability.hpp
/// @brief What a chunk's role needs of a robot: the schemas the role runs (the chunk's
/// fingerprint pins their definitions). Any robot that has them can play the role, whatever
/// its type name; type names stay a fast index, not the test.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla {

/// @brief The distinct schema names the role's nodes run, sorted. Empty for a partner role
/// that owns no node (any robot can be it).
[[nodiscard]] std::vector<std::string> roleNeeds(const FirstLevelChunk& chunk, ChunkRole role);

/// @brief A canonical text of roleNeeds ("cs_own,ps4,ps5"; "" when it needs nothing):
/// equal signatures, equal needs.
[[nodiscard]] std::string capabilitySignature(const FirstLevelChunk& chunk, ChunkRole role);

/// @brief Whether `robot` has every schema the role runs (by name; the caller checks the
/// fingerprint against the team's definitions).
[[nodiscard]] bool canPlay(const Team& team, RobotId robot, const FirstLevelChunk& chunk, ChunkRole role);

/// @brief Whether the team defines every schema of the chunk exactly as when it was
/// harvested (the fingerprint matches).
[[nodiscard]] bool definitionsMatch(const Team& team, const FirstLevelChunk& chunk);

/// @brief definitionsMatch with the team's fingerprint of each distinct schema set computed
/// once (a repository holds thousands of chunks over a few dozen schema sets).
class DefinitionCheck {
 public:
  explicit DefinitionCheck(const Team& team) : team_(team) {}
  /// @brief `schemas`: the distinct schema names, sorted, joined by ','.
  [[nodiscard]] bool matches(const std::string& schemas, const std::string& fingerprint);
  [[nodiscard]] bool matches(const FirstLevelChunk& chunk);

 private:
  const Team& team_;
  std::map<std::string, std::optional<std::string>, std::less<>> fingerprints_;
  std::vector<std::string> texts_;  // schemaDefinitionText by schema id, made on first use
};

/// @brief The distinct schema names of the chunk's nodes, sorted, joined by ','.
[[nodiscard]] std::string schemaSetText(const FirstLevelChunk& chunk);

/// @brief The roles of the chunk that `robot` can play, in role order; empty when the
/// team's definitions differ from the chunk's.
[[nodiscard]] std::vector<ChunkRole> playableRoles(const Team& team, RobotId robot, const FirstLevelChunk& chunk);

}  // namespace sbcorla
