#include "sbcorla/chunks/coalition_store.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "sbcorla/chunks/capability.hpp"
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

/// Each role's capability signature in role order, '*' before a served role's, joined by ';'.
std::string rolesText(const CoalitionTemplate& c) {
  std::vector<char> served(c.robotCount(), 0);
  for (const CoalitionGoal& g : c.goals) served[g.robot] = 1;
  std::string text;
  for (std::size_t r = 0; r < c.robotCount(); ++r)
    text +=
        (r ? ";" : "") + std::string(served[r] ? "*" : "") + capabilitySignature(c.graph, static_cast<ChunkRole>(r));
  return text;
}

/// The fingerprint and the roles' texts (rolesText) sorted: templates of one shape need the
/// same robots and serve the same of them.
std::string shapeText(const CoalitionTemplate& c) {
  const std::string roles = rolesText(c);
  std::vector<std::string> parts;
  for (std::size_t at = 0; at <= roles.size();) {
    const std::size_t end = std::min(roles.find(';', at), roles.size());
    parts.push_back(roles.substr(at, end - at));
    at = end + 1;
  }
  std::sort(parts.begin(), parts.end());
  std::string text = c.graph.fingerprint;
  for (const auto& p : parts) text += ";" + p;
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
        "TEXT NOT NULL, roles TEXT NOT NULL, shape TEXT NOT NULL, harvested INTEGER NOT NULL DEFAULT 1, body TEXT NOT "
        "NULL)");
    db_->exec("CREATE INDEX IF NOT EXISTS coalitions_by_shape ON coalitions (outputs, shape, cost, id)");
  }
  // Memory-mapped reads: a search reads hundreds of templates spread over the file.
  db_->exec("PRAGMA mmap_size=268435456");
  table_ = hasTable(*db_);
}

CoalitionStore::~CoalitionStore() = default;

ChunkRepository::StoreResult CoalitionStore::store(const std::vector<CoalitionTemplate>& templates) {
  if (!table_) throw std::logic_error("the coalition store was opened read-only");
  ChunkRepository::StoreResult r;
  SqliteTransaction t(*db_);
  SqliteStatement insert(
      db_->handle(),
      "INSERT INTO coalitions (key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, body) VALUES "
      "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(key) DO UPDATE SET harvested = harvested + 1");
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
        .bind(7, schemaSetText(c.graph))
        .bind(8, rolesText(c))
        .bind(9, shapeText(c))
        .bind(10, coalitionToText(c));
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

CoalitionStore::Found CoalitionStore::serving(const Filter& filter) const {
  Found found;
  if (!table_) return found;
  std::vector<std::string> sorted = filter.required;
  std::sort(sorted.begin(), sorted.end());
  std::string outputs;
  for (const auto& t : sorted) outputs += (outputs.empty() ? "" : ",") + t;
  // In the (outputs, shape, cost, id) index's order the first row of each shape is its
  // cheapest (then oldest): no sort, and the others' bodies are never read.
  SqliteStatement q(db_->handle(),
                    "SELECT shape, id, cost, schemas, fingerprint, roles, body FROM coalitions WHERE outputs = ? "
                    "ORDER BY shape, cost, id");
  q.bind(1, outputs);
  struct Kept {
    double cost;
    std::int64_t id;
    std::string body;
  };
  std::vector<Kept> kept;
  std::string shape;
  std::size_t shapes = 0;
  while (q.step()) {
    ++found.read;
    std::string rowShape = q.text(0);
    if (found.read > 1 && rowShape == shape) continue;
    shape = std::move(rowShape);
    ++shapes;
    if (!filter.definitionsOk(q.text(3), q.text(4))) continue;
    const std::string roles = q.text(5);
    bool playable = true;
    for (std::size_t at = 0; playable && at <= roles.size();) {
      const std::size_t end = std::min(roles.find(';', at), roles.size());
      const std::size_t from = at < roles.size() && roles[at] == '*' ? at + 1 : at;
      playable = filter.playable(roles.substr(from, end - from));
      at = end + 1;
    }
    if (playable) kept.push_back({q.real(2), q.integer(1), q.text(6)});
  }
  std::sort(kept.begin(), kept.end(),
            [](const Kept& a, const Kept& b) { return a.cost != b.cost ? a.cost < b.cost : a.id < b.id; });
  found.templates.reserve(kept.size());
  for (const Kept& k : kept) found.templates.push_back(coalitionFromText(k.body));
  found.sameShape = found.read - shapes;
  return found;
}

std::size_t CoalitionStore::pruneSameShape(bool dryRun) {
  if (!table_) return 0;
  const char* dearer =
      "SELECT id FROM (SELECT id, ROW_NUMBER() OVER (PARTITION BY outputs, shape ORDER BY cost, id) AS rank FROM "
      "coalitions) WHERE rank > 1";
  SqliteTransaction t(*db_);
  SqliteStatement count(db_->handle(), std::string("SELECT COUNT(*) FROM (") + dearer + ")");
  count.step();
  const auto n = static_cast<std::size_t>(count.integer(0));
  if (!dryRun) {
    db_->exec(std::string("DELETE FROM coalitions WHERE id IN (") + dearer + ")");
    t.commit();
  }
  return n;
}

std::size_t CoalitionStore::size() const {
  if (!table_) return 0;
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM coalitions");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

}  // namespace sbcorla
