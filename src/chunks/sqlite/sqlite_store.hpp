#pragma once
// The SQLite backend of LearnedStore: one file (WAL, safe for several processes at once)
// holding the chunk tables (chunk_tables.hpp), the coalition tables (coalition_tables.hpp)
// and accommodation's evidence (evidence_table.hpp), through one connection. A mutex per
// store serialises the calls, so that threads may share it (the connection's prepared
// statements are reused from call to call). A lock another writer held past the lock
// timeout (StoreOptions) is thrown as StoreLocked naming the store; a repository in a place
// that cannot be written is read as SqliteMode::ReadOnly says (util/sqlite.hpp).

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/chunks/store_factory.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteChunkTables;
class SqliteCoalitionTables;

/// The file a SQLite location names: the path after `sqlite:` (after `sqlite://`, which must
/// be followed by an absolute path), or the location itself. std::invalid_argument for an
/// empty path or `sqlite://` before a relative one.
std::filesystem::path sqlitePathOf(const std::string& location);

/// The backend the factory registers for the scheme `sqlite` and for plain paths.
StoreBackend sqliteBackend();

class SqliteStore final : public LearnedStore {
 public:
  /// Opens `file` (ReadWrite: creating or upgrading it); `location` names it in messages.
  /// `immutable` (ReadOnly only) reads it as a file nothing changes, as SqliteDatabase does by
  /// itself where the file cannot be written (tests force it).
  SqliteStore(std::filesystem::path file, std::string location, Access access, const StoreOptions& options = {},
              bool immutable = false);
  ~SqliteStore() override;

  [[nodiscard]] std::string location() const override { return location_; }
  [[nodiscard]] Access access() const override { return access_; }
  [[nodiscard]] bool writable() const override;
  [[nodiscard]] int schemaVersion() const override;
  [[nodiscard]] bool integrityOk() const override;

  StoreResult storeChunks(const std::vector<FirstLevelChunk>& chunks) override;
  [[nodiscard]] std::vector<StoredChunk> queryStored(const std::optional<std::string>& outputType,
                                                     const std::optional<std::string>& robotType,
                                                     SkippedRows* skipped) const override;
  using LearnedStore::relevantTo;
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(const std::vector<std::string>& outputTypes,
                                                        const std::vector<std::vector<std::string>>& robotSchemaSets,
                                                        SkippedRows* skipped) const override;
  [[nodiscard]] std::size_t chunkCount() const override;
  using LearnedStore::recordUse;
  std::size_t recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) override;
  void recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) override;
  [[nodiscard]] ChunkRecords records() const override;
  PruneResult prune(std::optional<std::size_t> capacity, bool dryRun) override;

  StoreResult storeCoalitions(const std::vector<CoalitionTemplate>& templates) override;
  LearnedResult storeLearned(const std::vector<FirstLevelChunk>& chunks, const std::vector<ChunkOutcomes>& outcomes,
                             const std::vector<CoalitionTemplate>& templates) override;
  LearnedResult importLearned(const std::vector<ChunkWithUsage>& chunks,
                              const std::vector<CoalitionTemplate>& templates,
                              const std::vector<EvidenceRow>& evidence) override;
  [[nodiscard]] std::vector<CoalitionTemplate> allCoalitions(SkippedRows* skipped) const override;
  CoalitionFound visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const override;
  [[nodiscard]] std::optional<CoalitionTemplate> coalitionById(std::int64_t id, SkippedRows* skipped) const override;
  [[nodiscard]] std::size_t coalitionCount() const override;
  std::size_t pruneSameShape(bool dryRun) override;

  [[nodiscard]] std::vector<EvidenceRow> evidence() const override;
  void addEvidence(const std::vector<EvidenceRow>& delta) override;

  /// Whether the file is read as immutable (a place that cannot be written).
  [[nodiscard]] bool immutable() const;

 private:
  /// Runs `f` under the mutex, a lock that outlasted the timeout thrown as StoreLocked.
  template <class F>
  auto locked(F&& f) const -> decltype(f());
  // Recursive: a visitor of visitServing may call back into the store (coalitionById).
  mutable std::recursive_mutex mutex_;
  std::string location_;
  std::filesystem::path file_;
  Access access_;
  double lockTimeoutSeconds_;
  std::unique_ptr<SqliteDatabase> db_;
  std::unique_ptr<SqliteChunkTables> chunks_;
  std::unique_ptr<SqliteCoalitionTables> coalitions_;
};

}  // namespace sbcorla
