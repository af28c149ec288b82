#include "sqlite/sqlite_store.hpp"

#include <unistd.h>

#include <stdexcept>

#include "sbcorla/util/sqlite.hpp"
#include "sqlite/chunk_tables.hpp"
#include "sqlite/coalition_tables.hpp"
#include "sqlite/evidence_table.hpp"

namespace sbcorla {

namespace {
constexpr int kBusyTimeoutMs = 30000;  // another process's write waits, never fails at once

bool startsWithScheme(const std::string& location) {
  constexpr std::string_view kScheme = "sqlite:";
  if (location.size() < kScheme.size()) return false;
  for (std::size_t i = 0; i < kScheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(location[i])) != kScheme[i]) return false;
  return true;
}
}  // namespace

std::filesystem::path sqlitePathOf(const std::string& location) {
  if (!startsWithScheme(location)) return location;
  std::string rest = location.substr(7);
  if (rest.starts_with("//")) {
    rest.erase(0, 2);
    if (rest.empty() || rest.front() != '/')
      throw std::invalid_argument(location +
                                  ": sqlite:// must be followed by an absolute path (sqlite:///dir/file.db); write "
                                  "sqlite:PATH for a relative one");
  }
  if (rest.empty()) throw std::invalid_argument(location + ": sqlite: must be followed by a file path");
  return rest;
}

StoreBackend sqliteBackend() {
  StoreBackend b;
  b.scheme = "sqlite";
  b.open = [](const std::string& location, StoreAccess access) -> std::shared_ptr<LearnedStore> {
    return std::make_shared<SqliteStore>(sqlitePathOf(location), redactedLocation(location), access);
  };
  b.exists = [](const std::string& location) { return std::filesystem::exists(sqlitePathOf(location)); };
  b.file = [](const std::string& location) { return std::optional<std::filesystem::path>(sqlitePathOf(location)); };
  return b;
}

SqliteStore::SqliteStore(std::filesystem::path file, std::string location, Access access)
    : location_(std::move(location)),
      file_(std::move(file)),
      access_(access),
      db_(std::make_unique<SqliteDatabase>(file_, kBusyTimeoutMs, access == Access::ReadOnly)),
      chunks_(std::make_unique<SqliteChunkTables>(*db_, location_, access)),
      coalitions_(std::make_unique<SqliteCoalitionTables>(*db_, access)) {}

SqliteStore::~SqliteStore() = default;

bool SqliteStore::writable() const {
  const std::lock_guard lock(mutex_);
  if (access_ == Access::ReadWrite) return !db_->readOnly();
  // Opened read-only: whether the file's permissions would let a ReadWrite open write it.
  return ::access(file_.c_str(), W_OK) == 0;
}

int SqliteStore::schemaVersion() const {
  const std::lock_guard lock(mutex_);
  return chunks_->fileVersion();
}

bool SqliteStore::integrityOk() const {
  const std::lock_guard lock(mutex_);
  return chunks_->integrityOk();
}

StoreResult SqliteStore::storeChunks(const std::vector<FirstLevelChunk>& chunks) {
  const std::lock_guard lock(mutex_);
  return chunks_->store(chunks);
}

std::vector<StoredChunk> SqliteStore::queryStored(const std::optional<std::string>& outputType,
                                                  const std::optional<std::string>& robotType) const {
  const std::lock_guard lock(mutex_);
  return chunks_->queryStored(outputType, robotType);
}

std::vector<FirstLevelChunk> SqliteStore::relevantTo(
    const std::vector<std::string>& outputTypes, const std::vector<std::vector<std::string>>& robotSchemaSets) const {
  const std::lock_guard lock(mutex_);
  return chunks_->relevantTo(outputTypes, robotSchemaSets);
}

std::size_t SqliteStore::chunkCount() const {
  const std::lock_guard lock(mutex_);
  return chunks_->size();
}

std::size_t SqliteStore::recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) {
  const std::lock_guard lock(mutex_);
  return chunks_->recordUse(keys, unixSeconds);
}

void SqliteStore::recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) {
  const std::lock_guard lock(mutex_);
  chunks_->recordOutcomes(outcomes);
}

ChunkRecords SqliteStore::records() const {
  const std::lock_guard lock(mutex_);
  return chunks_->records();
}

PruneResult SqliteStore::prune(std::optional<std::size_t> capacity, bool dryRun) {
  const std::lock_guard lock(mutex_);
  return chunks_->prune(capacity, dryRun);
}

StoreResult SqliteStore::storeCoalitions(const std::vector<CoalitionTemplate>& templates) {
  const std::lock_guard lock(mutex_);
  return coalitions_->store(templates);
}

std::vector<CoalitionTemplate> SqliteStore::allCoalitions() const {
  const std::lock_guard lock(mutex_);
  return coalitions_->all();
}

CoalitionFound SqliteStore::visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const {
  const std::lock_guard lock(mutex_);
  return coalitions_->visitServing(filter, visit);
}

std::optional<CoalitionTemplate> SqliteStore::coalitionById(std::int64_t id) const {
  const std::lock_guard lock(mutex_);
  return coalitions_->byId(id);
}

std::size_t SqliteStore::coalitionCount() const {
  const std::lock_guard lock(mutex_);
  return coalitions_->size();
}

std::size_t SqliteStore::pruneSameShape(bool dryRun) {
  const std::lock_guard lock(mutex_);
  return coalitions_->pruneSameShape(dryRun);
}

std::vector<EvidenceRow> SqliteStore::evidence() const {
  const std::lock_guard lock(mutex_);
  return readEvidence(*db_);
}

void SqliteStore::addEvidence(const std::vector<EvidenceRow>& delta) {
  const std::lock_guard lock(mutex_);
  if (access_ == Access::ReadOnly) throw std::logic_error("the evidence store was opened read-only");
  sbcorla::addEvidence(*db_, delta);
}

}  // namespace sbcorla
