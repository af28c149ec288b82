#pragma once
// The SQLite backend's first-level chunks: the tables `meta`, `chunks` (each chunk once, by
// key, with its usage figures), `signatures`, `chunk_roles` and `signature_schemas` (each
// role's capability signature, indexed by schema name). Used by SqliteStore, which holds the
// connection and serialises the calls; the contracts are LearnedStore's.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/chunks/store_types.hpp"
#include "store_prune.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteStatement;

class SqliteChunkTables {
 public:
  /// Checks (ReadOnly) or creates and upgrades (ReadWrite, one transaction) the tables of
  /// `db`; `location` names the store in messages.
  SqliteChunkTables(SqliteDatabase& db, const std::string& location, StoreAccess access);
  ~SqliteChunkTables();
  SqliteChunkTables(const SqliteChunkTables&) = delete;
  SqliteChunkTables& operator=(const SqliteChunkTables&) = delete;

  StoreResult store(const std::vector<FirstLevelChunk>& chunks);
  [[nodiscard]] std::vector<StoredChunk> queryStored(const std::optional<std::string>& outputType = std::nullopt,
                                                     const std::optional<std::string>& robotType = std::nullopt,
                                                     SkippedRows* skipped = nullptr) const;
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(const std::vector<std::string>& outputTypes,
                                                        const std::vector<std::vector<std::string>>& robotSchemaSets,
                                                        SkippedRows* skipped) const;
  std::size_t recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds);
  void recordOutcomes(const std::vector<ChunkOutcomes>& outcomes);
  /// Merges each entry's figures into its chunk, which store() has just stored or counted
  /// (one harvest each, which the entry's own harvest figure replaces); the merge rule is
  /// LearnedStore::importLearned's.
  void mergeUsage(const std::vector<ChunkWithUsage>& chunks);
  [[nodiscard]] ChunkRecords records() const;
  PruneResult prune(std::optional<std::size_t> capacity, bool dryRun);
  [[nodiscard]] std::size_t size() const;
  /// The schema version of the file as it was opened (older when read-only).
  [[nodiscard]] int fileVersion() const { return version_; }
  [[nodiscard]] bool integrityOk() const;

  using Row = PruneRow;

 private:
  [[nodiscard]] std::vector<Row> rows() const;
  [[nodiscard]] bool indexed() const { return version_ >= 3; }
  SqliteDatabase* db_;
  std::unique_ptr<SqliteStatement> insert_, harvested_;
  int version_ = 0;
};

}  // namespace sbcorla
