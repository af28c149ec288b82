#include "postgres/pg_schema.hpp"

#include <stdexcept>
#include <string>

#include "sbcorla/chunks/learned_store.hpp"

namespace sbcorla {

namespace {

/// Version 4, the first the PostgreSQL backend wrote (the SQLite backend's versions 1 to 3
/// never existed here): every table at once.
constexpr const char* kVersion4 = R"SQL(
CREATE TABLE IF NOT EXISTS chunks (id BIGSERIAL PRIMARY KEY, key TEXT NOT NULL, output_type TEXT NOT NULL,
  robot_type TEXT NOT NULL, cost DOUBLE PRECISION NOT NULL, schemas INTEGER NOT NULL, robots INTEGER NOT NULL,
  fingerprint TEXT NOT NULL, body TEXT NOT NULL, harvested BIGINT NOT NULL DEFAULT 1, used BIGINT NOT NULL DEFAULT 0,
  last_used BIGINT NOT NULL DEFAULT 0, trials BIGINT NOT NULL DEFAULT 0, successes BIGINT NOT NULL DEFAULT 0);
CREATE UNIQUE INDEX IF NOT EXISTS chunks_by_key ON chunks (md5(key));
CREATE INDEX IF NOT EXISTS chunks_by_output_and_type ON chunks (output_type, robot_type);
CREATE INDEX IF NOT EXISTS chunks_by_output_and_robots ON chunks (output_type, robots);
CREATE TABLE IF NOT EXISTS signatures (id BIGSERIAL PRIMARY KEY, needs TEXT NOT NULL);
CREATE UNIQUE INDEX IF NOT EXISTS signatures_by_needs ON signatures (md5(needs));
CREATE TABLE IF NOT EXISTS chunk_roles (chunk_id BIGINT NOT NULL REFERENCES chunks (id) ON DELETE CASCADE,
  role INTEGER NOT NULL, signature_id BIGINT NOT NULL, PRIMARY KEY (chunk_id, role));
CREATE INDEX IF NOT EXISTS chunk_roles_by_signature ON chunk_roles (signature_id, chunk_id);
CREATE TABLE IF NOT EXISTS signature_schemas (schema TEXT NOT NULL, signature_id BIGINT NOT NULL,
  size INTEGER NOT NULL, PRIMARY KEY (schema, signature_id));
CREATE TABLE IF NOT EXISTS coalition_shapes (id BIGSERIAL PRIMARY KEY, outputs TEXT NOT NULL, shape TEXT NOT NULL);
CREATE UNIQUE INDEX IF NOT EXISTS coalition_shapes_by_text ON coalition_shapes (md5(outputs), md5(shape));
CREATE TABLE IF NOT EXISTS coalitions (id BIGSERIAL PRIMARY KEY, key TEXT NOT NULL, robots INTEGER NOT NULL,
  served INTEGER NOT NULL, cost DOUBLE PRECISION NOT NULL, fingerprint TEXT NOT NULL, outputs TEXT NOT NULL,
  schemas TEXT NOT NULL, roles TEXT NOT NULL, shape TEXT NOT NULL, shape_key BIGINT NOT NULL, whole BOOLEAN NOT NULL,
  types TEXT NOT NULL, harvested BIGINT NOT NULL DEFAULT 1, body TEXT NOT NULL);
CREATE UNIQUE INDEX IF NOT EXISTS coalitions_by_key ON coalitions (md5(key));
CREATE INDEX IF NOT EXISTS coalitions_by_shape_key ON coalitions (md5(outputs), shape_key, cost, id);
CREATE TABLE IF NOT EXISTS online_evidence (schema TEXT NOT NULL, robot_type TEXT NOT NULL, robot TEXT NOT NULL,
  trials BIGINT NOT NULL, successes BIGINT NOT NULL, PRIMARY KEY (schema, robot_type, robot));
CREATE TABLE IF NOT EXISTS write_tokens (token TEXT PRIMARY KEY, at TIMESTAMPTZ NOT NULL DEFAULT now());
)SQL";

/// The upgrades from each version to the next, from 4 on: a later version appends its step
/// (ALTER TABLE ...) here and raises LearnedStore::kSchemaVersion.
struct Upgrade {
  int from;
  const char* sql;
};
constexpr Upgrade kUpgrades[] = {{0, kVersion4}};

int versionIn(pqxx::transaction_base& t) {
  const pqxx::result r = t.exec("SELECT value FROM meta WHERE key = 'schema_version'");
  return r.empty() ? 0 : std::stoi(r[0][0].as<std::string>());
}

void refuseNewer(const PgSession& s, int version) {
  if (version > LearnedStore::kSchemaVersion)
    throw std::runtime_error(s.where().redacted + ": repository schema version " + std::to_string(version) +
                             " is newer than this sbcorla's (" + std::to_string(LearnedStore::kSchemaVersion) + ")");
}

}  // namespace

bool pgRepositoryExists(pqxx::transaction_base& t) {
  // to_regclass looks the names up through search_path: the location's schema.
  return t.exec("SELECT to_regclass('meta') IS NOT NULL AND to_regclass('chunks') IS NOT NULL")[0][0].as<bool>();
}

int openPgSchema(PgSession& session, StoreAccess access) {
  int version = 0;
  if (access == StoreAccess::ReadOnly) {
    bool exists = false;
    session.read([&](pqxx::transaction_base& t) {
      exists = pgRepositoryExists(t);
      if (exists) version = versionIn(t);
    });
    if (!exists) throw std::runtime_error(session.where().redacted + ": not an sbcorla chunk repository (no tables)");
    refuseNewer(session, version);
    return version;
  }
  session.setUp([&](pqxx::work& t) {
    const std::string schema = session.where().schema;
    // One opener at a time creates or upgrades a repository; the others then find it done.
    t.exec_params("SELECT pg_advisory_xact_lock(hashtext('sbcorla repository ' || current_database() || '.' || $1))",
                  schema);
    t.exec("CREATE SCHEMA IF NOT EXISTS " + quotedIdentifier(schema));
    t.exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    version = versionIn(t);
    refuseNewer(session, version);
    for (const Upgrade& u : kUpgrades)
      if (u.from >= version && version < LearnedStore::kSchemaVersion) t.exec(u.sql);
    if (version != LearnedStore::kSchemaVersion)
      t.exec_params(
          "INSERT INTO meta (key, value) VALUES ('schema_version', $1) ON CONFLICT (key) DO UPDATE SET value = "
          "EXCLUDED.value",
          std::to_string(LearnedStore::kSchemaVersion));
    // Tokens only matter for a commit in doubt, checked right after reconnecting.
    t.exec("DELETE FROM write_tokens WHERE at < now() - interval '1 day'");
  });
  return LearnedStore::kSchemaVersion;
}

}  // namespace sbcorla
