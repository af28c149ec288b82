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

bool hasShapeKey(SqliteDatabase& db) {
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM pragma_table_info('coalitions') WHERE name = 'shape_key'");
  q.step();
  return q.integer(0) == 1;
}

bool hasIndex(SqliteDatabase& db, const std::string& name) {
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM sqlite_master WHERE type = 'index' AND name = ?");
  q.bind(1, name);
  q.step();
  return q.integer(0) == 1;
}

bool hasUnkeyedRows(SqliteDatabase& db) {
  SqliteStatement q(db.handle(), "SELECT 1 FROM coalitions WHERE shape_key IS NULL LIMIT 1");
  return q.step();
}

/// Whether keyShapes() has something to do: a file from before the shape keys, or rows an
/// older sbcorla added since (it leaves the column NULL).
bool needsKeys(SqliteDatabase& db) {
  return !hasShapeKey(db) || !hasIndex(db, "coalitions_by_shape_key") || hasUnkeyedRows(db);
}

/// Gives every row without a shape key the id of its (outputs, shape) in `coalition_shapes`.
/// Ids are exact, not hashes: equal keys mean equal shapes, so serving() can drop all but the
/// first row of a key without reading the shape. Each step is idempotent.
void keyShapes(SqliteDatabase& db) {
  if (!hasShapeKey(db)) db.exec("ALTER TABLE coalitions ADD COLUMN shape_key INTEGER");
  db.exec(
      "CREATE TABLE IF NOT EXISTS coalition_shapes (id INTEGER PRIMARY KEY, outputs TEXT NOT NULL, shape TEXT NOT "
      "NULL, UNIQUE (outputs, shape))");
  db.exec(
      "INSERT OR IGNORE INTO coalition_shapes (outputs, shape) SELECT outputs, shape FROM coalitions WHERE shape_key "
      "IS NULL ORDER BY id");
  db.exec(
      "UPDATE coalitions SET shape_key = (SELECT s.id FROM coalition_shapes s WHERE s.outputs = coalitions.outputs "
      "AND s.shape = coalitions.shape) WHERE shape_key IS NULL");
  db.exec("CREATE INDEX IF NOT EXISTS coalitions_by_shape_key ON coalitions (outputs, shape_key, cost, id)");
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
        "NULL, shape_key INTEGER)");
    // Still used by pruneSameShape, by reads of files with unkeyed rows and by older sbcorla.
    db_->exec("CREATE INDEX IF NOT EXISTS coalitions_by_shape ON coalitions (outputs, shape, cost, id)");
    if (needsKeys(*db_)) {
      SqliteTransaction t(*db_);  // keyShapes checks again: another process may have upgraded it meanwhile
      keyShapes(*db_);
      t.commit();
    }
  }
  // Memory-mapped reads: a search reads hundreds of templates spread over the file.
  db_->exec("PRAGMA mmap_size=268435456");
  table_ = hasTable(*db_);
  keyed_ = table_ && hasShapeKey(*db_);
}

CoalitionStore::~CoalitionStore() = default;

ChunkRepository::StoreResult CoalitionStore::store(const std::vector<CoalitionTemplate>& templates) {
  if (!table_) throw std::logic_error("the coalition store was opened read-only");
  ChunkRepository::StoreResult r;
  SqliteTransaction t(*db_);
  SqliteStatement insert(
      db_->handle(),
      "INSERT INTO coalitions (key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, body, "
      "shape_key) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(key) DO UPDATE SET harvested = harvested + 1, "
      "shape_key = COALESCE(shape_key, excluded.shape_key)");
  SqliteStatement known(db_->handle(), "SELECT 1 FROM coalitions WHERE key = ?");
  SqliteStatement addShape(db_->handle(), "INSERT OR IGNORE INTO coalition_shapes (outputs, shape) VALUES (?, ?)");
  SqliteStatement findShape(db_->handle(), "SELECT id FROM coalition_shapes WHERE outputs = ? AND shape = ?");
  for (const CoalitionTemplate& c : templates) {
    const std::string key = c.key();
    known.bind(1, key);
    const bool present = known.step();
    known.reset();
    const std::string outputs = outputsText(c), shape = shapeText(c);
    addShape.bind(1, outputs).bind(2, shape).step();
    addShape.reset();
    findShape.bind(1, outputs).bind(2, shape);
    if (!findShape.step()) throw std::logic_error("coalition store: a shape just stored is missing");
    const std::int64_t shapeKey = findShape.integer(0);
    findShape.reset();
    insert.bind(1, key)
        .bind(2, static_cast<std::int64_t>(c.robotCount()))
        .bind(3, static_cast<std::int64_t>(c.servedCount()))
        .bind(4, c.cost())
        .bind(5, c.graph.fingerprint)
        .bind(6, outputs)
        .bind(7, schemaSetText(c.graph))
        .bind(8, rolesText(c))
        .bind(9, shape)
        .bind(10, coalitionToText(c))
        .bind(11, shapeKey);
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

namespace {
/// A read transaction for the statements of one serving(): one snapshot (a writer in another
/// process cannot change rows between the scan and the reads by id), and one lock instead of
/// one per statement (each took a file lock and a stat, a third of the reads' time).
class ReadSnapshot {
 public:
  explicit ReadSnapshot(SqliteDatabase& db) : db_(db) { db_.exec("BEGIN"); }
  ~ReadSnapshot() {
    try {
      db_.exec("COMMIT");  // nothing was written: ends the read
    } catch (...) {        // destructor: the connection is closed soon anyway
    }
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  SqliteDatabase& db_;
};

/// Whether some robot type can play each role of `roles` (rolesText), served or not.
bool everyRolePlayable(const CoalitionStore::Filter& filter, const std::string& roles) {
  for (std::size_t at = 0; at <= roles.size();) {
    const std::size_t end = std::min(roles.find(';', at), roles.size());
    const std::size_t from = at < roles.size() && roles[at] == '*' ? at + 1 : at;
    if (!filter.playable(roles.substr(from, end - from))) return false;
    at = end + 1;
  }
  return true;
}
}  // namespace

CoalitionStore::Found CoalitionStore::visitServing(const Filter& filter, const Visit& visit) const {
  Found found;
  if (!table_) return found;
  std::vector<std::string> sorted = filter.required;
  std::sort(sorted.begin(), sorted.end());
  std::string outputs;
  for (const auto& t : sorted) outputs += (outputs.empty() ? "" : ",") + t;
  std::size_t shapes = 0;
  const ReadSnapshot snapshot(*db_);
  // In an (outputs, shape or shape_key, cost, id) index's order the first row of each shape
  // is its cheapest (then oldest): no sort, and the others' bodies are never read.
  bool unkeyed = !keyed_;
  if (keyed_) {
    // Index-only: the keys are small integers, so the scan touches a few index pages and no
    // row; then only the first row of each key is read, by id.
    std::vector<std::int64_t> firsts;
    SqliteStatement scan(db_->handle(),
                         "SELECT shape_key, id FROM coalitions WHERE outputs = ? ORDER BY shape_key, cost, id");
    scan.bind(1, outputs);
    std::int64_t key = 0;
    while (scan.step()) {
      if (scan.isNull(0)) {  // a row an older sbcorla added since the file was keyed: NULLs come first
        unkeyed = true;
        break;
      }
      ++found.read;
      if (found.read > 1 && scan.integer(0) == key) continue;
      key = scan.integer(0);
      firsts.push_back(scan.integer(1));
    }
    if (!unkeyed) {
      shapes = firsts.size();
      std::sort(firsts.begin(), firsts.end());  // rowid order: the table's pages in file order
      SqliteStatement row(db_->handle(), "SELECT cost, schemas, fingerprint, roles, body FROM coalitions WHERE id = ?");
      for (const std::int64_t id : firsts) {
        row.bind(1, id);
        if (!row.step()) throw std::logic_error("coalition store: a row just indexed is missing");
        if (filter.definitionsOk(row.text(1), row.text(2)) && everyRolePlayable(filter, row.text(3))) {
          ++found.kept;
          visit(id, row.real(0), row.textView(4));
        }
        row.reset();
      }
    } else {
      found.read = 0;
    }
  }
  if (unkeyed) {  // a file from before the shape keys, opened read-only (never written)
    SqliteStatement q(db_->handle(),
                      "SELECT shape, id, cost, schemas, fingerprint, roles, body FROM coalitions WHERE outputs = ? "
                      "ORDER BY shape, cost, id");
    q.bind(1, outputs);
    std::string shape;
    while (q.step()) {
      ++found.read;
      std::string rowShape = q.text(0);
      if (found.read > 1 && rowShape == shape) continue;
      shape = std::move(rowShape);
      ++shapes;
      if (filter.definitionsOk(q.text(3), q.text(4)) && everyRolePlayable(filter, q.text(5))) {
        ++found.kept;
        visit(q.integer(1), q.real(2), q.textView(6));
      }
    }
  }
  found.sameShape = found.read - shapes;
  return found;
}

CoalitionStore::Found CoalitionStore::serving(const Filter& filter) const {
  struct Kept {
    double cost;
    std::int64_t id;
    CoalitionTemplate t;
  };
  std::vector<Kept> kept;
  // Parsed straight from SQLite's buffer as each row is read (a copy of every body first
  // was a hundred more fresh heap pages, each first touch a page fault).
  Found found = visitServing(filter, [&](std::int64_t id, double cost, std::string_view body) {
    kept.push_back({cost, id, coalitionFromText(body)});
  });
  std::sort(kept.begin(), kept.end(),
            [](const Kept& a, const Kept& b) { return a.cost != b.cost ? a.cost < b.cost : a.id < b.id; });
  found.templates.reserve(kept.size());
  for (Kept& k : kept) found.templates.push_back(std::move(k.t));
  return found;
}

std::optional<CoalitionTemplate> CoalitionStore::byId(std::int64_t id) const {
  if (!table_) return std::nullopt;
  if (!byId_) byId_ = std::make_unique<SqliteStatement>(db_->handle(), "SELECT body FROM coalitions WHERE id = ?");
  byId_->bind(1, id);
  std::optional<CoalitionTemplate> t;
  if (byId_->step()) t = coalitionFromText(byId_->textView(0));
  byId_->reset();
  return t;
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
