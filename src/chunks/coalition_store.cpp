#include "sbcorla/chunks/coalition_store.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "sbcorla/util/sqlite.hpp"

namespace sbcorla {

namespace {
/// The distinct types the template's goals give, sorted, joined by ','.
std::string outputsText(const CoalitionTemplate& c) {
  std::set<std::string> types;
  for (const CoalitionGoal& g : c.goals) types.insert(g.info);
  std::string text;
  for (const auto& t : types) text += (text.empty() ? "" : ",") + t;
  return text;
}

/// The distinct schema names of its nodes, sorted, joined by ','.
std::string schemasText(const CoalitionTemplate& c) {
  std::set<std::string> names;
  for (const ChunkNode& n : c.graph.nodes) names.insert(n.schema);
  std::string text;
  for (const auto& t : names) text += (text.empty() ? "" : ",") + t;
  return text;
}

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
        "NULL, served INTEGER NOT NULL, cost REAL NOT NULL, fingerprint TEXT NOT NULL, outputs TEXT NOT NULL, schemas "
        "TEXT NOT NULL, "
        "harvested INTEGER NOT NULL DEFAULT 1, body TEXT NOT NULL)");
    db_->exec("CREATE INDEX IF NOT EXISTS coalitions_by_outputs ON coalitions (outputs, fingerprint)");
  }
  table_ = hasTable(*db_);
}

CoalitionStore::~CoalitionStore() = default;

ChunkRepository::StoreResult CoalitionStore::store(const std::vector<CoalitionTemplate>& templates) {
  if (!table_) throw std::logic_error("the coalition store was opened read-only");
  ChunkRepository::StoreResult r;
  SqliteTransaction t(*db_);
  SqliteStatement insert(
      db_->handle(),
      "INSERT INTO coalitions (key, robots, served, cost, fingerprint, outputs, schemas, body) VALUES "
      "(?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(key) DO UPDATE SET harvested = harvested + 1");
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
        .bind(6, outputsText(c))
        .bind(7, schemasText(c))
        .bind(8, coalitionToText(c));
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
  while (q.step()) out.push_back(coalitionFromText(q.text(0)));
  return out;
}

std::vector<CoalitionTemplate> CoalitionStore::serving(const std::vector<std::string>& required,
                                                       const DefinitionsCheck& definitionsOk) const {
  std::vector<CoalitionTemplate> out;
  if (!table_) return out;
  std::vector<std::string> sorted = required;
  std::sort(sorted.begin(), sorted.end());
  std::string outputs;
  for (const auto& t : sorted) outputs += (outputs.empty() ? "" : ",") + t;
  SqliteStatement q(db_->handle(), "SELECT schemas, fingerprint, body FROM coalitions WHERE outputs = ? ORDER BY id");
  q.bind(1, outputs);
  while (q.step())
    if (definitionsOk(q.text(0), q.text(1))) out.push_back(coalitionFromText(q.text(2)));
  return out;
}

std::size_t CoalitionStore::size() const {
  if (!table_) return 0;
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM coalitions");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

}  // namespace sbcorla
