#pragma once
/// @file chunk_library.hpp
/// @brief The specific repository for one team and task (Algorithm 5, step 1): the
/// relevant first-level chunks, combined into ranked second-level chunks per robot type,
/// and what no chunk covers.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

/// @brief One first-level chunk per required type, for one robot type (spec section 5).
/// Nodes the parts share on the receiving robot are counted once; helpers of different
/// parts are counted apart here and may turn out to be the same robot when bound.
struct SecondLevelChunk {
  std::string robotType;
  std::vector<std::size_t> parts;  ///< index into ChunkLibrary::relevant(), in task order
  double cost = 0;                 ///< merged: shared nodes and sensors once
  std::size_t schemas = 0;         ///< merged node count
  std::size_t robots = 0;          ///< roles: the receiver plus every part's helpers
  double success = 1;              ///< product of the parts' posterior success (chunk_record.hpp)
};

/// @brief A robot type of the team that no chunk serves completely.
struct CoverageGap {
  std::string robotType;
  std::vector<RobotId> robots;            ///< the team's robots of that type
  std::vector<std::string> missingTypes;  ///< required types without an applicable chunk
};

/// @brief Limits on how many combinations step 1 builds.
struct ChunkLibraryLimits {
  std::size_t perTypeAndOutput = 32;  ///< best first-level chunks kept per (robot type, output)
  std::size_t perRobotType = 256;     ///< second-level chunks per robot type, cheapest parts first
};

/// @brief Relevant chunks for a problem: output type required by the task, every schema
/// known to the team with the same definitions (the fingerprint matches), and every role
/// playable by some robot type of the team: a type plays a role when its robots have every
/// schema the role runs (capability.hpp), whatever the type's name. Second-level chunks
/// combine one relevant chunk per required type for a robot type that plays the receiving
/// role (the combinations with the cheapest parts, up to the limit; each combination once),
/// sorted by merged cost, then posterior success (higher first), then schemas, then robots.
///
/// With a ranking (chunk_record.hpp), a first-level chunk's posterior success is
/// (k * declared + successes) / (k + trials), declared being the product of its nodes'
/// declared success: among chunks of equal cost the one with the higher posterior comes
/// first, and a chunk with trials whose posterior is under the task's min_success is not
/// relevant (rejectedByRecord()). Without trials a chunk ranks by its declared success.
class ChunkLibrary {
 public:
  ChunkLibrary(const Problem& problem, std::vector<FirstLevelChunk> candidates, ChunkLibraryLimits limits = {},
               const ChunkRanking& ranking = {});

  [[nodiscard]] const std::vector<FirstLevelChunk>& relevant() const { return relevant_; }
  /// @brief Chunks offered that were not relevant, and of those the ones rejected only
  /// because their definitions changed (fingerprint mismatch).
  [[nodiscard]] std::size_t rejected() const { return rejected_; }
  [[nodiscard]] std::size_t rejectedDefinitions() const { return rejectedDefinitions_; }
  /// @brief Chunks rejected because they are not chunks harvesting makes (chunkDefect: a
  /// cycle, an edge out of range, ...): rows of a foreign or older writer, skipped.
  [[nodiscard]] std::size_t rejectedMalformed() const { return rejectedMalformed_; }
  /// @brief Chunks rejected because their record puts them under the task's min_success.
  [[nodiscard]] std::size_t rejectedByRecord() const { return rejectedByRecord_; }
  /// @brief The posterior success of a relevant chunk.
  [[nodiscard]] double posterior(std::size_t chunk) const { return posterior_[chunk]; }
  /// @brief Ranked second-level chunks of a robot type (empty when it is not covered).
  [[nodiscard]] const std::vector<SecondLevelChunk>& forType(const std::string& robotType) const;
  [[nodiscard]] std::size_t secondLevelCount() const;
  [[nodiscard]] const std::vector<CoverageGap>& gaps() const { return gaps_; }
  /// @brief Schema ids of each relevant chunk's nodes, resolved against the team.
  [[nodiscard]] const std::vector<SchemaId>& schemaIds(std::size_t chunk) const { return schemaIds_[chunk]; }
  /// @brief The team's robot types, in order of first appearance.
  [[nodiscard]] const std::vector<std::string>& types() const { return types_; }
  /// @brief Indexes into types() of the robot types that can play `role` of a relevant chunk;
  /// the chunk's own type for the role, when the team has it, comes first.
  [[nodiscard]] const std::vector<std::uint32_t>& playedBy(std::size_t chunk, ChunkRole role) const {
    return playedBy_[chunk][role];
  }
  /// @brief Relevant chunks whose recorded type differs from the type that plays a role in
  /// the team (the "substitution" of a known type by a capable one).
  [[nodiscard]] std::size_t substituted() const { return substituted_; }

 private:
  std::vector<FirstLevelChunk> relevant_;
  std::vector<std::vector<SchemaId>> schemaIds_;
  std::vector<double> posterior_;
  std::vector<std::vector<std::vector<std::uint32_t>>> playedBy_;  // [chunk][role] -> type indexes
  std::vector<std::string> types_;                                 // robot types of the team, first appearance
  std::vector<std::vector<SecondLevelChunk>> byType_;
  std::vector<CoverageGap> gaps_;
  std::size_t rejected_ = 0, rejectedDefinitions_ = 0, rejectedByRecord_ = 0, rejectedMalformed_ = 0, substituted_ = 0;
};

}  // namespace sbcorla
