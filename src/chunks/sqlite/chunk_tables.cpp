#include "sqlite/chunk_tables.hpp"

#include <set>
#include <stdexcept>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sqlite/chunk_schema.hpp"
#include "store_rows.hpp"

namespace sbcorla {

SqliteChunkTables::SqliteChunkTables(SqliteDatabase& db, const std::string& location, StoreAccess access) : db_(&db) {
  if (access == StoreAccess::ReadOnly) {
    SqliteStatement tables(db_->handle(),
                           "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name IN ('meta', 'chunks')");
    tables.step();
    if (tables.integer(0) != 2) throw std::runtime_error(location + ": not an sbcorla chunk repository");
    version_ = repository_detail::schemaVersionOf(*db_);
    repository_detail::refuseNewer(location, version_);
    return;
  }
  if (db_->readOnly()) throw std::runtime_error(location + ": the repository is read-only");
  SqliteTransaction t(*db_);
  repository_detail::createOrUpgrade(*db_, location);
  t.commit();
  version_ = LearnedStore::kSchemaVersion;
  insert_ = std::make_unique<SqliteStatement>(
      db_->handle(),
      "INSERT OR IGNORE INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body, "
      "harvested) VALUES (?, ?, ?, ?, ?, ?, ?, ?, 1)");
  harvested_ =
      std::make_unique<SqliteStatement>(db_->handle(), "UPDATE chunks SET harvested = harvested + 1 WHERE key = ?");
}

SqliteChunkTables::~SqliteChunkTables() = default;

StoreResult SqliteChunkTables::store(const std::vector<FirstLevelChunk>& chunks) {
  if (!insert_) throw std::logic_error("the chunk repository was opened read-only");
  StoreResult r;
  SqliteTransaction t(*db_);
  repository_detail::RoleIndexer roles(*db_);
  for (const auto& c : chunks) {
    const std::string key = c.key();
    insert_->bind(1, key)
        .bind(2, c.outputType)
        .bind(3, c.receiverType())
        .bind(4, c.cost)
        .bind(5, static_cast<std::int64_t>(c.schemaCount()))
        .bind(6, static_cast<std::int64_t>(c.robotCount()))
        .bind(7, c.fingerprint)
        .bind(8, chunkToJson(c).dump());
    insert_->step();
    insert_->reset();
    if (db_->changes() > 0) {
      roles.index(db_->lastInsertRowid(), c);
      ++r.added;
    } else {
      harvested_->bind(1, key).step();
      harvested_->reset();
      ++r.present;
    }
  }
  t.commit();
  return r;
}

std::vector<StoredChunk> SqliteChunkTables::queryStored(const std::optional<std::string>& outputType,
                                                        const std::optional<std::string>& robotType,
                                                        SkippedRows* skipped) const {
  const bool recorded = version_ >= 4;
  std::string sql = recorded    ? "SELECT id, body, harvested, used, last_used, trials, successes FROM chunks"
                    : indexed() ? "SELECT id, body, harvested, used, last_used FROM chunks"
                                : "SELECT id, body FROM chunks";
  if (outputType || robotType) sql += " WHERE ";
  if (outputType) sql += "output_type = ?1";
  if (outputType && robotType) sql += " AND ";
  if (robotType) sql += "robot_type = ?2";
  sql += " ORDER BY id";
  SqliteStatement q(db_->handle(), sql);
  if (outputType) q.bind(1, *outputType);
  if (robotType) q.bind(2, *robotType);
  std::vector<StoredChunk> out;
  while (q.step()) {
    auto chunk = chunkOfRow(q.integer(0), q.textView(1), skipped);
    if (!chunk) continue;
    StoredChunk s{q.integer(0), std::move(*chunk), {}};
    if (indexed()) s.usage = {q.integer(2), q.integer(3), q.integer(4)};
    if (recorded) {
      s.usage.trials = q.integer(5);
      s.usage.successes = q.integer(6);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<SqliteChunkTables::Row> SqliteChunkTables::rows() const {
  std::vector<Row> out;
  if (!indexed()) {  // an older file opened read-only: the roles come from the bodies
    for (const StoredChunk& s : queryStored()) {
      out.push_back({s.id, s.chunk.key(), s.chunk.outputType, s.chunk.fingerprint, s.chunk.cost,
                     store_rows::roleSignatures(s.chunk), s.usage});
    }
    return out;
  }
  SqliteStatement q(
      db_->handle(),
      "SELECT id, key, output_type, fingerprint, cost, harvested, used, last_used FROM chunks ORDER BY id");
  while (q.step())
    out.push_back(
        {q.integer(0), q.text(1), q.text(2), q.text(3), q.real(4), {}, {q.integer(5), q.integer(6), q.integer(7)}});
  SqliteStatement roles(db_->handle(),
                        "SELECT r.chunk_id, s.needs FROM chunk_roles r JOIN signatures s ON s.id = r.signature_id "
                        "ORDER BY r.chunk_id, r.role");
  std::size_t at = 0;
  while (roles.step()) {
    const std::int64_t id = roles.integer(0);
    while (at < out.size() && out[at].id < id) ++at;
    if (at == out.size() || out[at].id != id)
      throw std::runtime_error("chunk repository: roles indexed for chunk " + std::to_string(id) +
                               ", which is missing");
    out[at].signatures.push_back(roles.text(1));
  }
  return out;
}

std::size_t SqliteChunkTables::recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) {
  if (!insert_) throw std::logic_error("the chunk repository was opened read-only");
  SqliteTransaction t(*db_);
  SqliteStatement use(db_->handle(), "UPDATE chunks SET used = used + 1, last_used = ? WHERE key = ?");
  std::size_t counted = 0;
  for (const std::string& key : std::set<std::string>(keys.begin(), keys.end())) {
    use.bind(1, unixSeconds).bind(2, key).step();
    use.reset();
    counted += static_cast<std::size_t>(db_->changes());
  }
  t.commit();
  return counted;
}

void SqliteChunkTables::recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) {
  if (!insert_) throw std::logic_error("the chunk repository was opened read-only");
  SqliteTransaction t(*db_);
  repository_detail::RoleIndexer roles(*db_);
  SqliteStatement add(db_->handle(), "UPDATE chunks SET trials = trials + ?, successes = successes + ? WHERE key = ?");
  for (const ChunkOutcomes& o : outcomes) {
    if (o.trials < 0 || o.successes < 0 || o.successes > o.trials)
      throw std::invalid_argument("chunk outcomes: need 0 <= successes <= trials, got " + std::to_string(o.successes) +
                                  " of " + std::to_string(o.trials));
    const std::string key = o.chunk.key();
    add.bind(1, o.trials).bind(2, o.successes).bind(3, key).step();
    add.reset();
    if (db_->changes() > 0) continue;
    insert_->bind(1, key)
        .bind(2, o.chunk.outputType)
        .bind(3, o.chunk.receiverType())
        .bind(4, o.chunk.cost)
        .bind(5, static_cast<std::int64_t>(o.chunk.schemaCount()))
        .bind(6, static_cast<std::int64_t>(o.chunk.robotCount()))
        .bind(7, o.chunk.fingerprint)
        .bind(8, chunkToJson(o.chunk).dump());
    insert_->step();
    insert_->reset();
    roles.index(db_->lastInsertRowid(), o.chunk);
    add.bind(1, o.trials).bind(2, o.successes).bind(3, key).step();
    add.reset();
  }
  t.commit();
}

void SqliteChunkTables::mergeUsage(const std::vector<ChunkWithUsage>& chunks) {
  if (!insert_) throw std::logic_error("the chunk repository was opened read-only");
  SqliteTransaction t(*db_);
  SqliteStatement merge(db_->handle(),
                        "UPDATE chunks SET harvested = harvested - 1 + ?, used = used + ?, last_used = MAX(last_used, "
                        "?), trials = trials + ?, successes = successes + ? WHERE key = ?");
  for (const ChunkWithUsage& c : chunks) {
    const ChunkUsage& u = c.usage;
    merge.bind(1, u.harvested).bind(2, u.used).bind(3, u.lastUsed).bind(4, u.trials).bind(5, u.successes);
    merge.bind(6, c.chunk.key()).step();
    merge.reset();
  }
  t.commit();
}

ChunkRecords SqliteChunkTables::records() const {
  ChunkRecords out;
  if (version_ < 4) return out;
  SqliteStatement q(db_->handle(), "SELECT key, trials, successes FROM chunks WHERE trials > 0");
  while (q.step()) out[q.text(0)] = {q.integer(1), q.integer(2)};
  return out;
}

std::size_t SqliteChunkTables::size() const {
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM chunks");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

bool SqliteChunkTables::integrityOk() const {
  SqliteStatement q(db_->handle(), "PRAGMA integrity_check");
  return q.step() && q.text(0) == "ok";
}

}  // namespace sbcorla
