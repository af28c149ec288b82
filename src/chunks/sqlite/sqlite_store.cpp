#include "sqlite/sqlite_store.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#include "sbcorla/util/sqlite.hpp"
#include "sqlite/chunk_tables.hpp"
#include "sqlite/coalition_tables.hpp"
#include "sqlite/evidence_table.hpp"
#include "store_rows.hpp"

namespace sbcorla {

namespace {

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
  b.open = [](const std::string& location, StoreAccess access,
              const StoreOptions& options) -> std::shared_ptr<LearnedStore> {
    return std::make_shared<SqliteStore>(sqlitePathOf(location), redactedLocation(location), access, options);
  };
  b.exists = [](const std::string& location) { return std::filesystem::exists(sqlitePathOf(location)); };
  b.file = [](const std::string& location) { return std::optional<std::filesystem::path>(sqlitePathOf(location)); };
  return b;
}

template <class F>
auto SqliteStore::locked(F&& f) const -> decltype(f()) {
  const std::lock_guard lock(mutex_);
  try {
    return std::forward<F>(f)();
  } catch (const SqliteBusy&) {
    throw StoreLocked(location_, lockTimeoutSeconds_);
  }
}

SqliteStore::SqliteStore(std::filesystem::path file, std::string location, Access access, const StoreOptions& options,
                         bool immutable)
    : location_(std::move(location)),
      file_(std::move(file)),
      access_(access),
      lockTimeoutSeconds_(options.lockTimeoutSeconds) {
  const auto mode = access == Access::ReadWrite ? SqliteMode::ReadWrite
                    : immutable                 ? SqliteMode::Immutable
                                                : SqliteMode::ReadOnly;
  const double ms = std::min(options.lockTimeoutSeconds * 1000.0, static_cast<double>(INT_MAX));
  locked([&] {
    db_ = std::make_unique<SqliteDatabase>(file_, static_cast<int>(std::lround(ms)), mode);
    chunks_ = std::make_unique<SqliteChunkTables>(*db_, location_, access);
    coalitions_ = std::make_unique<SqliteCoalitionTables>(*db_, access);
  });
}

SqliteStore::~SqliteStore() = default;

bool SqliteStore::writable() const {
  const std::lock_guard lock(mutex_);
  if (access_ == Access::ReadWrite) return !db_->readOnly();
  // Opened read-only: whether a ReadWrite open would be allowed, i.e. whether the file can be
  // written and its directory too (SQLite writes its -wal and -shm files beside it).
  const std::filesystem::path dir = file_.has_parent_path() ? file_.parent_path() : std::filesystem::path(".");
  return !db_->immutable() && ::access(file_.c_str(), W_OK) == 0 && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

bool SqliteStore::immutable() const {
  const std::lock_guard lock(mutex_);
  return db_->immutable();
}

int SqliteStore::schemaVersion() const {
  return locked([&] { return chunks_->fileVersion(); });
}

bool SqliteStore::integrityOk() const {
  return locked([&] { return chunks_->integrityOk(); });
}

StoreResult SqliteStore::storeChunks(const std::vector<FirstLevelChunk>& chunks) {
  return locked([&] { return chunks_->store(chunks); });
}

std::vector<StoredChunk> SqliteStore::queryStored(const std::optional<std::string>& outputType,
                                                  const std::optional<std::string>& robotType,
                                                  SkippedRows* skipped) const {
  return locked([&] { return chunks_->queryStored(outputType, robotType, skipped); });
}

std::vector<FirstLevelChunk> SqliteStore::relevantTo(const std::vector<std::string>& outputTypes,
                                                     const std::vector<std::vector<std::string>>& robotSchemaSets,
                                                     SkippedRows* skipped) const {
  return locked([&] { return chunks_->relevantTo(outputTypes, robotSchemaSets, skipped); });
}

std::size_t SqliteStore::chunkCount() const {
  return locked([&] { return chunks_->size(); });
}

std::size_t SqliteStore::recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) {
  return locked([&] { return chunks_->recordUse(keys, unixSeconds); });
}

void SqliteStore::recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) {
  locked([&] { chunks_->recordOutcomes(outcomes); });
}

ChunkRecords SqliteStore::records() const {
  return locked([&] { return chunks_->records(); });
}

PruneResult SqliteStore::prune(std::optional<std::size_t> capacity, bool dryRun) {
  return locked([&] { return chunks_->prune(capacity, dryRun); });
}

StoreResult SqliteStore::storeCoalitions(const std::vector<CoalitionTemplate>& templates) {
  return locked([&] { return coalitions_->store(templates); });
}

LearnedResult SqliteStore::storeLearned(const std::vector<FirstLevelChunk>& chunks,
                                        const std::vector<ChunkOutcomes>& outcomes,
                                        const std::vector<CoalitionTemplate>& templates) {
  return locked([&] {
    if (access_ == Access::ReadOnly) throw std::logic_error("the repository was opened read-only");
    LearnedResult r;
    try {
      SqliteTransaction t(*db_);  // each table's own transaction is a savepoint of this one
      r.chunks = chunks_->store(chunks);
      if (!outcomes.empty()) chunks_->recordOutcomes(outcomes);
      if (!templates.empty()) r.coalitions = coalitions_->store(templates);
      t.commit();
    } catch (...) {
      coalitions_->forgetTables();  // the tables the first templates create are rolled back too
      throw;
    }
    return r;
  });
}

LearnedResult SqliteStore::importLearned(const std::vector<ChunkWithUsage>& chunks,
                                         const std::vector<CoalitionTemplate>& templates,
                                         const std::vector<EvidenceRow>& evidence) {
  store_rows::checkImport(chunks, evidence);  // before anything is written
  std::vector<FirstLevelChunk> plain;
  for (const ChunkWithUsage& c : chunks) plain.push_back(c.chunk);
  return locked([&] {
    if (access_ == Access::ReadOnly) throw std::logic_error("the repository was opened read-only");
    LearnedResult r;
    try {
      SqliteTransaction t(*db_);
      r.chunks = chunks_->store(plain);
      chunks_->mergeUsage(chunks);
      if (!templates.empty()) r.coalitions = coalitions_->store(templates);
      if (!evidence.empty()) sbcorla::addEvidence(*db_, evidence);
      t.commit();
    } catch (...) {
      coalitions_->forgetTables();
      throw;
    }
    return r;
  });
}

std::vector<CoalitionTemplate> SqliteStore::allCoalitions(SkippedRows* skipped) const {
  return locked([&] { return coalitions_->all(skipped); });
}

CoalitionFound SqliteStore::visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const {
  return locked([&] { return coalitions_->visitServing(filter, visit); });
}

std::optional<CoalitionTemplate> SqliteStore::coalitionById(std::int64_t id, SkippedRows* skipped) const {
  return locked([&] { return coalitions_->byId(id, skipped); });
}

std::size_t SqliteStore::coalitionCount() const {
  return locked([&] { return coalitions_->size(); });
}

std::size_t SqliteStore::pruneSameShape(bool dryRun) {
  return locked([&] { return coalitions_->pruneSameShape(dryRun); });
}

std::vector<EvidenceRow> SqliteStore::evidence() const {
  return locked([&] { return readEvidence(*db_); });
}

void SqliteStore::addEvidence(const std::vector<EvidenceRow>& delta) {
  if (access_ == Access::ReadOnly) throw std::logic_error("the evidence store was opened read-only");
  locked([&] { sbcorla::addEvidence(*db_, delta); });
}

}  // namespace sbcorla
