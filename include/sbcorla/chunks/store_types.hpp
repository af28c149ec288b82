#pragma once
/// @file store_types.hpp
/// @brief The values a learned store (learned_store.hpp) takes and gives: usage figures and
/// execution evidence of chunks, what a store or a prune did, what a search asks of the
/// coalition templates, and one row of accommodation's evidence; how a store is opened and
/// what it throws when another writer holds it. Plain values, whatever the backend.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/coalition.hpp"

namespace sbcorla {

/// @brief How a store is opened. ReadWrite creates a missing store and upgrades an older one
/// in place; ReadOnly never writes and never creates (an older store is read as it is).
enum class StoreAccess { ReadWrite, ReadOnly };

/// @brief How long a store waits, by default, for a lock another writer holds (seconds).
inline constexpr double kDefaultLockTimeoutSeconds = 5;

/// @brief How a store is opened, besides its access.
struct StoreOptions {
  /// How long an operation waits for a lock another writer holds before it fails with
  /// StoreLocked (>= 0; 0: not at all). Writes wait for each other; in SQLite's WAL mode a
  /// read never waits for a writer.
  double lockTimeoutSeconds = kDefaultLockTimeoutSeconds;
};

/// @brief An operation on a store gave up waiting for a lock another writer holds: nothing
/// of it was done. `what()` names the store and the wait.
class StoreLocked : public std::runtime_error {
 public:
  StoreLocked(const std::string& location, double waitedSeconds);
  [[nodiscard]] const std::string& location() const { return location_; }
  [[nodiscard]] double waitedSeconds() const { return waited_; }

 private:
  std::string location_;
  double waited_;
};

/// @brief A stored row that cannot be read as what it holds (a body that is not JSON or not
/// the backend's text, a field of the wrong type: written by an older or foreign program).
/// A search skips it and says so; a reader given no list to fill throws naming it.
struct SkippedRow {
  std::string table;  ///< "chunks" or "coalitions"
  std::int64_t id = 0;
  std::string why;
};
using SkippedRows = std::vector<SkippedRow>;

/// @brief "chunk row 7 cannot be read (WHY)" ("coalition row ..." for a template).
std::string skippedRowText(const SkippedRow& row);
/// @brief ": TEXT; TEXT; ..." of every row, to end a warning ("" for none).
std::string skippedRowsSuffix(const SkippedRows& rows);

/// @brief How often a stored chunk was harvested and used, and how it fared when executed.
struct ChunkUsage {
  std::int64_t harvested = 0;  ///< times a store saw it (new or present)
  std::int64_t used = 0;       ///< times it was part of a plan a chunk search returned
  std::int64_t lastUsed = 0;   ///< unix seconds (UTC) of the last use; 0: never
  std::int64_t trials = 0;     ///< executions with an outcome for every node (online accommodation)
  std::int64_t successes = 0;  ///< of those, the ones where every node succeeded
};

/// @brief Execution evidence about one chunk, to add to its usage figures.
struct ChunkOutcomes {
  FirstLevelChunk chunk;  ///< stored (counted as harvested once) when the store lacks it
  std::int64_t trials = 0, successes = 0;
};

/// @brief A chunk with the usage figures an import restores (LearnedStore::importLearned).
struct ChunkWithUsage {
  FirstLevelChunk chunk;
  ChunkUsage usage;
};

/// @brief Why `usage` cannot be a chunk's figures (a figure below 0, or successes above
/// trials), or empty when it can.
std::string usageDefect(const ChunkUsage& usage);

/// @brief A stored chunk with its row id (the storage order) and usage figures.
struct StoredChunk {
  std::int64_t id = 0;
  FirstLevelChunk chunk;
  ChunkUsage usage;
};

/// @brief What a prune removed (or, dry, would remove).
struct PruneResult {
  std::vector<std::string> dominated;  ///< keys removed as dominated
  std::vector<std::string> overflow;   ///< keys removed beyond the capacity
  std::size_t kept = 0;                ///< chunks left
  std::size_t protectedKept = 0;       ///< kept beyond the capacity, as the only chunk of their pair
};

/// @brief What storing a batch (of chunks or of coalition templates) did.
struct StoreResult {
  std::size_t added = 0;    ///< new ones
  std::size_t present = 0;  ///< identical ones already stored
};

/// @brief What storing a harvest or an import did.
struct LearnedResult {
  StoreResult chunks, coalitions;
};

/// @brief What a search asks of the coalition templates it reads.
struct CoalitionFilter {
  std::vector<std::string> required;  ///< the task's types: a template must give exactly these
  /// Whether its schemas (distinct names, sorted, joined by ',') and fingerprint fit the team;
  /// empty: not checked here (a search checks the few templates it lays instead).
  std::function<bool(const std::string& schemas, const std::string& fingerprint)> definitionsOk;
  /// Whether some robot of the team can play a role needing these schemas (capability.hpp).
  std::function<bool(std::string_view signature)> playable;
};

/// @brief What a look-up of serving templates found.
struct CoalitionFound {
  std::vector<CoalitionTemplate> templates;  ///< by cost, then id (empty from visitServing)
  std::size_t read = 0;                      ///< rows with the required outputs
  std::size_t sameShape = 0;                 ///< left out: a cheaper template has the same shape
  std::size_t kept = 0;                      ///< the filter accepted (serving() returns these)
  SkippedRows skipped;                       ///< rows that could not be read, left out
};

/// @brief What a search needs of a template before its body: its id (for coalitionById()),
/// its cost, how many roles it serves, its roles' needs (coalitionRolesText) and its robot
/// types in role order (coalitionTypesText). The texts are valid during the visit only.
struct CoalitionCandidate {
  std::int64_t id = 0;
  double cost = 0;
  std::size_t served = 0;
  std::string_view roles, types;
};

/// @brief Told of each template serving() would return, in no set order.
using CoalitionVisit = std::function<void(const CoalitionCandidate&)>;

/// @brief One row of what accommodation learned (online/accommodation.hpp): the trials and
/// successes of one schema run by one robot of one type.
struct EvidenceRow {
  std::string schema, robotType, robot;
  std::int64_t trials = 0, successes = 0;
};

}  // namespace sbcorla
