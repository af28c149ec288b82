#pragma once
/// @file repository.hpp
/// @brief The SCS repository (spec section 5): first-level chunks in one SQLite file (WAL,
/// safe for several processes at once), each stored once, indexed by output type and by the
/// capability signature of each role, with usage figures per chunk. The general repository
/// is the file; a specific repository is a query (relevantTo).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteStatement;

/// @brief How often a stored chunk was harvested and used, and how it fared when executed.
struct ChunkUsage {
  std::int64_t harvested = 0;  ///< times store() saw it (new or present)
  std::int64_t used = 0;       ///< times it was part of a plan a chunk search returned
  std::int64_t lastUsed = 0;   ///< unix seconds (UTC) of the last use; 0: never
  std::int64_t trials = 0;     ///< executions with an outcome for every node (online accommodation)
  std::int64_t successes = 0;  ///< of those, the ones where every node succeeded
};

/// @brief Execution evidence about one chunk, to add to its usage figures.
struct ChunkOutcomes {
  FirstLevelChunk chunk;  ///< stored (counted as harvested once) when the repository lacks it
  std::int64_t trials = 0, successes = 0;
};

/// @brief A stored chunk with its row id (the storage order) and usage figures.
struct StoredChunk {
  std::int64_t id = 0;
  FirstLevelChunk chunk;
  ChunkUsage usage;
};

/// @brief What prune() removed (or, dry, would remove).
struct PruneResult {
  std::vector<std::string> dominated;  ///< keys removed as dominated
  std::vector<std::string> overflow;   ///< keys removed beyond the capacity
  std::size_t kept = 0;                ///< chunks left
  std::size_t protectedKept = 0;       ///< kept beyond the capacity, as the only chunk of their pair
};

class ChunkRepository {
 public:
  /// 2: keys with edges in canonical order; 3: role signatures indexed, usage figures;
  /// 4: trials and successes per chunk.
  static constexpr int kSchemaVersion = 4;

  enum class Access { ReadWrite, ReadOnly };

  /// @brief Opens or creates the repository; throws std::runtime_error for a file that is
  /// not one, or that a newer sbcorla wrote. ReadWrite upgrades an older file in place, in
  /// one transaction, and refuses a file that cannot be written. ReadOnly opens an existing
  /// repository only and never writes it: an older file is read as it is (relevantTo then
  /// scans every chunk, usage figures read as zero).
  explicit ChunkRepository(const std::filesystem::path& file, Access access = Access::ReadWrite);
  ~ChunkRepository();
  ChunkRepository(const ChunkRepository&) = delete;
  ChunkRepository& operator=(const ChunkRepository&) = delete;

  struct StoreResult {
    std::size_t added = 0;    ///< new chunks
    std::size_t present = 0;  ///< identical chunks already stored
  };
  /// @brief Stores the chunks in one transaction (all or none); every chunk's harvest count
  /// goes up by one, new or present.
  StoreResult store(const std::vector<FirstLevelChunk>& chunks);

  /// @brief Chunks with the given output type and/or receiving robot type (all when both
  /// are empty), in the order they were stored.
  [[nodiscard]] std::vector<FirstLevelChunk> query(const std::optional<std::string>& outputType = std::nullopt,
                                                   const std::optional<std::string>& robotType = std::nullopt) const;
  /// @brief query() with row ids and usage figures.
  [[nodiscard]] std::vector<StoredChunk> queryStored(const std::optional<std::string>& outputType = std::nullopt,
                                                     const std::optional<std::string>& robotType = std::nullopt) const;

  /// @brief The chunks, in storage order, whose output type is one of `outputTypes` and each
  /// of whose roles needs (capability.hpp: roleNeeds) a subset of the schema names of some
  /// entry of `robotSchemaSets` (one per distinct robot; sorted or not). Found through the
  /// indexes: the signatures sharing a schema name with some robot (each counted once per
  /// distinct schema set, never per chunk), the roles of those a robot satisfies, and only
  /// the bodies of the chunks returned. The fingerprint is not checked (ChunkLibrary does).
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(
      const std::vector<std::string>& outputTypes, const std::vector<std::vector<std::string>>& robotSchemaSets) const;
  /// @brief relevantTo for the task's required types and the team's distinct schema sets.
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(const Problem& problem) const;

  /// @brief Counts one use, now, of each stored chunk named by key (one transaction); keys
  /// not stored are ignored. Returns how many chunks were counted.
  std::size_t recordUse(const std::vector<std::string>& keys);
  /// @brief recordUse at a given time (unix seconds).
  std::size_t recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds);

  /// @brief Adds execution evidence to the chunks' usage figures, in one transaction (all or
  /// none); a chunk not stored yet is stored first (harvested once), so that what was
  /// learned about it is kept.
  void recordOutcomes(const std::vector<ChunkOutcomes>& outcomes);
  /// @brief The chunks with trials > 0: their (trials, successes) by key (zero for an older
  /// file opened read-only).
  [[nodiscard]] ChunkRecords records() const;

  /// @brief Removes, in one transaction (rolled back when `dryRun`):
  /// 1. dominated chunks: another chunk has the same output type, fingerprint and role
  ///    signatures (role by role) and a cost lower by more than 1e-9 (equal costs are kept);
  /// 2. with a capacity, the least useful chunks while more than `capacity` are left, least
  ///    useful first: fewer uses, then fewer harvests, then older last use, then higher
  ///    cost, then newer row; a chunk that is the last left of its (output type, receiver's
  ///    signature) pair is never removed by this step.
  PruneResult prune(std::optional<std::size_t> capacity, bool dryRun);

  [[nodiscard]] std::size_t size() const;
  /// @brief The schema version of the file as it was opened (older when read-only).
  [[nodiscard]] int fileVersion() const { return version_; }
  /// @brief SQLite's integrity check.
  [[nodiscard]] bool integrityOk() const;

 private:
  struct Row;
  [[nodiscard]] std::vector<Row> rows() const;
  [[nodiscard]] bool indexed() const { return version_ >= 3; }
  std::unique_ptr<SqliteDatabase> db_;
  std::unique_ptr<SqliteStatement> insert_, harvested_;
  int version_ = kSchemaVersion;
};

}  // namespace sbcorla
