#include "sbcorla/chunks/repository.hpp"

#include <stdexcept>

#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/util/sqlite.hpp"

namespace sbcorla {

namespace {

int schemaVersionOf(SqliteDatabase& db) {
  SqliteStatement version(db.handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
  return version.step() ? std::stoi(version.text(0)) : 0;
}

void refuseNewer(const std::filesystem::path& file, int v) {
  if (v > ChunkRepository::kSchemaVersion)
    throw std::runtime_error(file.string() + ": repository schema version " + std::to_string(v) +
                             " is newer than this sbcorla's (" + std::to_string(ChunkRepository::kSchemaVersion) + ")");
}

}  // namespace

ChunkRepository::ChunkRepository(const std::filesystem::path& file, Access access)
    : db_(std::make_unique<SqliteDatabase>(file, 30000, access == Access::ReadOnly)) {
  if (access == Access::ReadOnly) {
    SqliteStatement tables(db_->handle(),
                           "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name IN ('meta', 'chunks')");
    tables.step();
    if (tables.integer(0) != 2) throw std::runtime_error(file.string() + ": not an sbcorla chunk repository");
    refuseNewer(file, schemaVersionOf(*db_));
    return;
  }
  if (db_->readOnly()) throw std::runtime_error(file.string() + ": the repository is read-only");
  SqliteTransaction t(*db_);
  db_->exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  db_->exec(
      "CREATE TABLE IF NOT EXISTS chunks (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, output_type TEXT NOT "
      "NULL, robot_type TEXT NOT NULL, cost REAL NOT NULL, schemas INTEGER NOT NULL, robots INTEGER NOT NULL, "
      "fingerprint TEXT NOT NULL, body TEXT NOT NULL)");
  db_->exec("CREATE INDEX IF NOT EXISTS chunks_by_output_and_type ON chunks (output_type, robot_type)");
  SqliteStatement version(db_->handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
  if (version.step()) {
    const int v = std::stoi(version.text(0));
    version.reset();
    refuseNewer(file, v);
    if (v == 1) migrateKeysFromVersion1();
  } else {
    SqliteStatement set(db_->handle(), "INSERT INTO meta (key, value) VALUES ('schema_version', ?)");
    set.bind(1, std::to_string(kSchemaVersion));
    set.step();
  }
  t.commit();
  insert_ = std::make_unique<SqliteStatement>(
      db_->handle(),
      "INSERT OR IGNORE INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
}

ChunkRepository::~ChunkRepository() = default;

// Version 1 keyed chunks with their edges in harvest order; version 2 sorts them, so that a
// chunk read back from the text format has the same key. Rekey every row (dropping rows
// that turn out to be the same chunk) inside the opening transaction.
void ChunkRepository::migrateKeysFromVersion1() {
  std::vector<std::pair<std::int64_t, std::string>> rows;
  {
    SqliteStatement all(db_->handle(), "SELECT id, body FROM chunks ORDER BY id");
    while (all.step()) rows.emplace_back(all.integer(0), all.text(1));
  }
  SqliteStatement find(db_->handle(), "SELECT id FROM chunks WHERE key = ? AND id <> ?");
  SqliteStatement rekey(db_->handle(), "UPDATE chunks SET key = ? WHERE id = ?");
  SqliteStatement drop(db_->handle(), "DELETE FROM chunks WHERE id = ?");
  for (const auto& [id, body] : rows) {
    const std::string key = chunkFromJson(nlohmann::json::parse(body)).key();
    find.bind(1, key).bind(2, id);
    const bool duplicate = find.step();
    find.reset();
    SqliteStatement& st = duplicate ? drop : rekey;
    if (!duplicate)
      st.bind(1, key).bind(2, id);
    else
      st.bind(1, id);
    st.step();
    st.reset();
  }
  db_->exec("UPDATE meta SET value = '2' WHERE key = 'schema_version'");
}

ChunkRepository::StoreResult ChunkRepository::store(const std::vector<FirstLevelChunk>& chunks) {
  if (!insert_) throw std::logic_error("the chunk repository was opened read-only");
  StoreResult r;
  SqliteTransaction t(*db_);
  for (const auto& c : chunks) {
    insert_->bind(1, c.key())
        .bind(2, c.outputType)
        .bind(3, c.receiverType())
        .bind(4, c.cost)
        .bind(5, static_cast<std::int64_t>(c.schemaCount()))
        .bind(6, static_cast<std::int64_t>(c.robotCount()))
        .bind(7, c.fingerprint)
        .bind(8, chunkToJson(c).dump());
    insert_->step();
    insert_->reset();
    (db_->changes() > 0 ? r.added : r.present)++;
  }
  t.commit();
  return r;
}

std::vector<FirstLevelChunk> ChunkRepository::query(const std::optional<std::string>& outputType,
                                                    const std::optional<std::string>& robotType) const {
  std::string sql = "SELECT body FROM chunks";
  if (outputType || robotType) sql += " WHERE ";
  if (outputType) sql += "output_type = ?1";
  if (outputType && robotType) sql += " AND ";
  if (robotType) sql += "robot_type = ?2";
  sql += " ORDER BY id";
  SqliteStatement q(db_->handle(), sql);
  if (outputType) q.bind(1, *outputType);
  if (robotType) q.bind(2, *robotType);
  std::vector<FirstLevelChunk> out;
  while (q.step()) out.push_back(chunkFromJson(nlohmann::json::parse(q.text(0))));
  return out;
}

std::size_t ChunkRepository::size() const {
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM chunks");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

bool ChunkRepository::integrityOk() const {
  SqliteStatement q(db_->handle(), "PRAGMA integrity_check");
  return q.step() && q.text(0) == "ok";
}

}  // namespace sbcorla
