#pragma once
// The PostgreSQL backend of LearnedStore: a repository is a schema of a PostgreSQL database
// (pg_location.hpp), with the SQLite backend's tables (pg_schema.cpp), reached through one
// connection (pg_session.hpp: retries, errors). A mutex per store serialises the calls, so
// that threads may share it. Every call is one transaction: a write is all or none, also
// when the connection is lost, and many processes may write one repository at once
// (pg_chunks.hpp: each chunk stored once, every harvest counted).

#include <memory>
#include <mutex>
#include <string>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/chunks/store_factory.hpp"

namespace sbcorla {

class PgSession;

/// The backend the factory registers for the schemes `postgresql` and `postgres`.
StoreBackend postgresBackend();

class PgStore final : public LearnedStore {
 public:
  /// Connects and opens the repository at `location` (ReadWrite: creating or upgrading it).
  PgStore(const std::string& location, Access access, const StoreOptions& options = {});
  ~PgStore() override;

  [[nodiscard]] std::string location() const override;
  [[nodiscard]] Access access() const override { return access_; }
  [[nodiscard]] bool writable() const override;
  [[nodiscard]] int schemaVersion() const override { return version_; }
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

 private:
  void mustWrite(const char* what) const;
  // Recursive: a visitor of visitServing may call back into the store (coalitionById).
  mutable std::recursive_mutex mutex_;
  std::unique_ptr<PgSession> session_;
  std::string lockSpace_;  // the repository's name in the database's advisory locks
  Access access_;
  int version_ = 0;
};

}  // namespace sbcorla
