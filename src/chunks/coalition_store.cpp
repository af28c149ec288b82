#include "sbcorla/chunks/coalition_store.hpp"

#include <stdexcept>

#include "sbcorla/util/sqlite.hpp"

namespace sbcorla {

namespace {
bool hasTable(SqliteDatabase& db) {
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = 'coalitions'");
  q.step();
  return q.integer(0) == 1;
}
}  // namespace

CoalitionStore::CoalitionStore(const std::filesystem::path& file, ChunkRepository::Access access)
    : db_(std::make_unique<SqliteDatabase>(file, 30000, access == ChunkRepository::Access::ReadOnly)) {
  if (access == ChunkRepository::Access::ReadWrite) {
    if (db_->readOnly()) throw std::runtime_error(file.string() + ": the repository is read-only");
    db_->exec(
        "CREATE TABLE IF NOT EXISTS coalitions (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, robots INTEGER NOT "
        "NULL, served INTEGER NOT NULL, cost REAL NOT NULL, fingerprint TEXT NOT NULL, harvested INTEGER NOT NULL "
        "DEFAULT 1, body TEXT NOT NULL)");
  }
  table_ = hasTable(*db_);
}

CoalitionStore::~CoalitionStore() = default;

ChunkRepository::StoreResult CoalitionStore::store(const std::vector<CoalitionTemplate>& templates) {
  if (!table_) throw std::logic_error("the coalition store was opened read-only");
  ChunkRepository::StoreResult r;
  SqliteTransaction t(*db_);
  SqliteStatement insert(db_->handle(),
                         "INSERT INTO coalitions (key, robots, served, cost, fingerprint, body) VALUES (?, ?, ?, ?, ?, "
                         "?) ON CONFLICT(key) DO UPDATE SET harvested = harvested + 1");
  SqliteStatement known(db_->handle(), "SELECT 1 FROM coalitions WHERE key = ?");
  for (const CoalitionTemplate& c : templates) {
    const std::string key = c.key();
    known.bind(1, key);
    const bool present = known.step();
    known.reset();
    insert.bind(1, key)
        .bind(2, static_cast<std::int64_t>(c.robotCount()))
        .bind(3, static_cast<std::int64_t>(c.servedCount()))
        .bind(4, c.cost())
        .bind(5, c.graph.fingerprint)
        .bind(6, coalitionToJson(c).dump());
    insert.step();
    insert.reset();
    (present ? r.present : r.added)++;
  }
  t.commit();
  return r;
}

std::vector<CoalitionTemplate> CoalitionStore::all() const {
  std::vector<CoalitionTemplate> out;
  if (!table_) return out;
  SqliteStatement q(db_->handle(), "SELECT body FROM coalitions ORDER BY id");
  while (q.step()) out.push_back(coalitionFromJson(nlohmann::json::parse(q.text(0))));
  return out;
}

std::size_t CoalitionStore::size() const {
  if (!table_) return 0;
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM coalitions");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

}  // namespace sbcorla
