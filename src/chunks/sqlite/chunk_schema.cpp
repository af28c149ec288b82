#include "sqlite/chunk_schema.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/learned_store.hpp"

namespace sbcorla::repository_detail {

namespace {

// Version 1 keyed chunks with their edges in harvest order; version 2 sorts them, so that a
// chunk read back from the text format has the same key. Rekey every row (dropping rows
// that turn out to be the same chunk).
void rekeyFromVersion1(SqliteDatabase& db) {
  std::vector<std::pair<std::int64_t, std::string>> rows;
  {
    SqliteStatement all(db.handle(), "SELECT id, body FROM chunks ORDER BY id");
    while (all.step()) rows.emplace_back(all.integer(0), all.text(1));
  }
  SqliteStatement find(db.handle(), "SELECT id FROM chunks WHERE key = ? AND id <> ?");
  SqliteStatement rekey(db.handle(), "UPDATE chunks SET key = ? WHERE id = ?");
  SqliteStatement drop(db.handle(), "DELETE FROM chunks WHERE id = ?");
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
}

void createIndexTables(SqliteDatabase& db) {
  db.exec("CREATE TABLE IF NOT EXISTS signatures (id INTEGER PRIMARY KEY, needs TEXT NOT NULL UNIQUE)");
  db.exec(
      "CREATE TABLE IF NOT EXISTS chunk_roles (chunk_id INTEGER NOT NULL, role INTEGER NOT NULL, signature_id "
      "INTEGER NOT NULL, PRIMARY KEY (chunk_id, role)) WITHOUT ROWID");
  db.exec("CREATE INDEX IF NOT EXISTS chunk_roles_by_signature ON chunk_roles (signature_id, chunk_id)");
  db.exec(
      "CREATE TABLE IF NOT EXISTS signature_schemas (schema TEXT NOT NULL, signature_id INTEGER NOT NULL, size "
      "INTEGER NOT NULL, PRIMARY KEY (schema, signature_id)) WITHOUT ROWID");
}

// Version 3 adds the usage figures (a chunk of an older file counts as harvested once, never
// used) and indexes every role's signature, read from the bodies once.
void upgradeFromVersion2(SqliteDatabase& db) {
  db.exec("ALTER TABLE chunks ADD COLUMN harvested INTEGER NOT NULL DEFAULT 1");
  db.exec("ALTER TABLE chunks ADD COLUMN used INTEGER NOT NULL DEFAULT 0");
  db.exec("ALTER TABLE chunks ADD COLUMN last_used INTEGER NOT NULL DEFAULT 0");
  createIndexTables(db);
  RoleIndexer indexer(db);
  SqliteStatement all(db.handle(), "SELECT id, body FROM chunks ORDER BY id");
  while (all.step()) indexer.index(all.integer(0), chunkFromJson(nlohmann::json::parse(all.text(1))));
}

// Version 4 adds each chunk's execution record (online accommodation); an older chunk has
// none yet.
void upgradeFromVersion3(SqliteDatabase& db) {
  db.exec("ALTER TABLE chunks ADD COLUMN trials INTEGER NOT NULL DEFAULT 0");
  db.exec("ALTER TABLE chunks ADD COLUMN successes INTEGER NOT NULL DEFAULT 0");
}

void setVersion(SqliteDatabase& db, int version) {
  SqliteStatement set(db.handle(), "INSERT OR REPLACE INTO meta (key, value) VALUES ('schema_version', ?)");
  set.bind(1, std::to_string(version));
  set.step();
}

}  // namespace

int schemaVersionOf(SqliteDatabase& db) {
  SqliteStatement version(db.handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
  return version.step() ? std::stoi(version.text(0)) : 0;
}

void refuseNewer(const std::string& location, int version) {
  if (version > LearnedStore::kSchemaVersion)
    throw std::runtime_error(location + ": repository schema version " + std::to_string(version) +
                             " is newer than this sbcorla's (" + std::to_string(LearnedStore::kSchemaVersion) + ")");
}

void createOrUpgrade(SqliteDatabase& db, const std::string& location) {
  db.exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  const int version = schemaVersionOf(db);
  refuseNewer(location, version);
  if (version == 0) {
    db.exec(
        "CREATE TABLE IF NOT EXISTS chunks (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, output_type TEXT NOT "
        "NULL, robot_type TEXT NOT NULL, cost REAL NOT NULL, schemas INTEGER NOT NULL, robots INTEGER NOT NULL, "
        "fingerprint TEXT NOT NULL, body TEXT NOT NULL, harvested INTEGER NOT NULL DEFAULT 1, used INTEGER NOT NULL "
        "DEFAULT 0, last_used INTEGER NOT NULL DEFAULT 0, trials INTEGER NOT NULL DEFAULT 0, successes INTEGER NOT "
        "NULL DEFAULT 0)");
    createIndexTables(db);
  }
  if (version == 1) rekeyFromVersion1(db);
  if (version == 1 || version == 2) upgradeFromVersion2(db);
  if (version >= 1 && version <= 3) upgradeFromVersion3(db);
  db.exec("CREATE INDEX IF NOT EXISTS chunks_by_output_and_type ON chunks (output_type, robot_type)");
  db.exec("CREATE INDEX IF NOT EXISTS chunks_by_output_and_robots ON chunks (output_type, robots)");
  if (version != LearnedStore::kSchemaVersion) setVersion(db, LearnedStore::kSchemaVersion);
}

RoleIndexer::RoleIndexer(SqliteDatabase& db)
    : addSignature_(db.handle(), "INSERT OR IGNORE INTO signatures (needs) VALUES (?)"),
      findSignature_(db.handle(), "SELECT id FROM signatures WHERE needs = ?"),
      addRole_(db.handle(), "INSERT INTO chunk_roles (chunk_id, role, signature_id) VALUES (?, ?, ?)"),
      addSchema_(db.handle(), "INSERT INTO signature_schemas (schema, signature_id, size) VALUES (?, ?, ?)"),
      db_(db) {}

void RoleIndexer::index(std::int64_t chunkId, const FirstLevelChunk& chunk) {
  for (std::size_t role = 0; role < chunk.robotCount(); ++role) {
    const std::vector<std::string> names = roleNeeds(chunk, static_cast<ChunkRole>(role));
    const std::string needs = needsText(names);
    addSignature_.bind(1, needs).step();
    addSignature_.reset();
    const bool added = db_.changes() > 0;
    findSignature_.bind(1, needs);
    if (!findSignature_.step()) throw std::logic_error("chunk repository: a signature just stored is missing");
    const std::int64_t signature = findSignature_.integer(0);
    findSignature_.reset();
    if (added)  // a new signature: index it under each of its schema names
      for (const std::string& name : names) {
        addSchema_.bind(1, name).bind(2, signature).bind(3, static_cast<std::int64_t>(names.size())).step();
        addSchema_.reset();
      }
    addRole_.bind(1, chunkId).bind(2, static_cast<std::int64_t>(role)).bind(3, signature).step();
    addRole_.reset();
  }
}

}  // namespace sbcorla::repository_detail
