#include "sqlite/coalition_tables.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/coalition_roles.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "store_rows.hpp"

namespace sbcorla {

namespace {
using store_rows::outputsText;
using store_rows::shapeText;

bool hasTable(const SqliteDatabase& db, const char* name) {
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
  q.bind(1, std::string(name));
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

/// The cheapest template of each (outputs, shape_key), the oldest on a tie, with what a search
/// asks before it needs the body, and how many rows share the shape. Clustered by its key:
/// a search reads one range of the file for its task instead of rows spread all over it.
constexpr const char* kCheapestTable =
    "CREATE TABLE IF NOT EXISTS coalition_cheapest (outputs TEXT NOT NULL, shape_key INTEGER NOT NULL, cost REAL NOT "
    "NULL, id INTEGER NOT NULL, served INTEGER NOT NULL, whole INTEGER NOT NULL, rows INTEGER NOT NULL, fingerprint "
    "TEXT NOT NULL, roles TEXT NOT NULL, types TEXT NOT NULL, PRIMARY KEY (outputs, shape_key)) WITHOUT ROWID";

/// Fills coalition_cheapest again from every keyed row. A row whose body cannot be read is
/// counted in its shape's rows but never its cheapest; a shape with no readable row gets one
/// that no search takes (not whole, infinitely dear: any new template of it replaces it).
void rebuildCheapest(SqliteDatabase& db) {
  db.exec(kCheapestTable);
  db.exec("DELETE FROM coalition_cheapest");
  SqliteStatement q(db.handle(),
                    "SELECT outputs, shape_key, cost, id, served, fingerprint, roles, body, COUNT(*) OVER "
                    "(PARTITION BY outputs, shape_key) FROM coalitions WHERE shape_key IS NOT NULL ORDER BY outputs, "
                    "shape_key, cost, id");
  SqliteStatement insert(db.handle(),
                         "INSERT INTO coalition_cheapest (outputs, shape_key, cost, id, served, whole, rows, "
                         "fingerprint, roles, types) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  SqliteStatement placeholder(db.handle(),
                              "INSERT OR IGNORE INTO coalition_cheapest (outputs, shape_key, cost, id, served, whole, "
                              "rows, fingerprint, roles, types) VALUES (?, ?, ?, ?, 0, 0, ?, '', '', '')");
  SqliteStatement drop(db.handle(), "DELETE FROM coalition_cheapest WHERE outputs = ? AND shape_key = ?");
  std::string outputs;
  std::int64_t key = 0;
  bool first = true, done = false;  // done: the shape's cheapest readable row is in
  while (q.step()) {
    if (first || q.integer(1) != key || q.textView(0) != outputs) {
      first = false;
      done = false;
      outputs = q.text(0);
      key = q.integer(1);
    }
    if (done) continue;
    SkippedRows unreadable;
    const auto c = templateOfRow(q.integer(3), q.textView(7), &unreadable);
    if (!c) {  // held for the shape until a readable row comes (INSERT OR IGNORE: the first only)
      placeholder.bind(1, outputs)
          .bind(2, key)
          .bind(3, std::numeric_limits<double>::infinity())
          .bind(4, q.integer(3))
          .bind(5, q.integer(8));
      placeholder.step();
      placeholder.reset();
      continue;
    }
    drop.bind(1, outputs).bind(2, key).step();  // a placeholder of unreadable cheaper rows
    drop.reset();
    insert.bind(1, outputs)
        .bind(2, key)
        .bind(3, q.real(2))
        .bind(4, q.integer(3))
        .bind(5, q.integer(4))
        .bind(6, static_cast<std::int64_t>(everyServedRoleGetsAll(*c)))
        .bind(7, q.integer(8))
        .bind(8, q.textView(5))
        .bind(9, q.textView(6))
        .bind(10, coalitionTypesText(*c));
    insert.step();
    insert.reset();
    done = true;
  }
}

/// Whether coalition_cheapest accounts for every row (an older sbcorla may have added or
/// pruned rows without it).
bool cheapestInStep(SqliteDatabase& db) {
  if (!hasTable(db, "coalition_cheapest")) return false;
  SqliteStatement q(
      db.handle(),
      "SELECT (SELECT COUNT(*) FROM coalitions) = (SELECT COALESCE(SUM(rows), 0) FROM coalition_cheapest)");
  q.step();
  return q.integer(0) == 1;
}
}  // namespace

SqliteCoalitionTables::SqliteCoalitionTables(SqliteDatabase& db, StoreAccess access) : db_(&db), access_(access) {
  if (access_ == StoreAccess::ReadWrite && hasTable(*db_, "coalitions")) prepare();
  haveTable();
}

void SqliteCoalitionTables::prepare() {
  db_->exec(
      "CREATE TABLE IF NOT EXISTS coalitions (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, robots INTEGER NOT "
      "NULL, served INTEGER NOT NULL, cost REAL NOT NULL, fingerprint TEXT NOT NULL, outputs TEXT NOT NULL, schemas "
      "TEXT NOT NULL, roles TEXT NOT NULL, shape TEXT NOT NULL, harvested INTEGER NOT NULL DEFAULT 1, body TEXT NOT "
      "NULL, shape_key INTEGER)");
  // Still used by pruneSameShape, by reads of files with unkeyed rows and by older sbcorla.
  db_->exec("CREATE INDEX IF NOT EXISTS coalitions_by_shape ON coalitions (outputs, shape, cost, id)");
  if (needsKeys(*db_) || !cheapestInStep(*db_)) {
    SqliteTransaction t(*db_);  // each step checks again: another process may have upgraded it meanwhile
    keyShapes(*db_);
    if (!cheapestInStep(*db_)) rebuildCheapest(*db_);
    t.commit();
  }
  table_ = false;
  haveTable();
}

bool SqliteCoalitionTables::haveTable() const {
  if (!table_) {
    table_ = hasTable(*db_, "coalitions");
    cheapest_ = table_ && hasTable(*db_, "coalition_cheapest");
  }
  return table_;
}

SqliteCoalitionTables::~SqliteCoalitionTables() = default;

void SqliteCoalitionTables::forgetTables() {
  byId_.reset();
  table_ = false;
  cheapest_ = false;
  haveTable();
}

StoreResult SqliteCoalitionTables::store(const std::vector<CoalitionTemplate>& templates) {
  if (access_ == StoreAccess::ReadOnly) throw std::logic_error("the coalition store was opened read-only");
  if (!haveTable() || !cheapest_) prepare();  // the first templates: the tables are created now
  StoreResult r;
  SqliteTransaction t(*db_);
  SqliteStatement insert(
      db_->handle(),
      "INSERT INTO coalitions (key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, body, "
      "shape_key) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(key) DO UPDATE SET harvested = harvested + 1, "
      "shape_key = COALESCE(shape_key, excluded.shape_key)");
  SqliteStatement known(db_->handle(), "SELECT 1 FROM coalitions WHERE key = ?");
  SqliteStatement addShape(db_->handle(), "INSERT OR IGNORE INTO coalition_shapes (outputs, shape) VALUES (?, ?)");
  SqliteStatement findShape(db_->handle(), "SELECT id FROM coalition_shapes WHERE outputs = ? AND shape = ?");
  SqliteStatement countRow(db_->handle(),
                           "UPDATE coalition_cheapest SET rows = rows + 1 WHERE outputs = ? AND shape_key = ?");
  // A new row is the newest: it replaces the shape's cheapest only when strictly cheaper.
  SqliteStatement offerCheapest(
      db_->handle(),
      "INSERT INTO coalition_cheapest (outputs, shape_key, cost, id, served, whole, rows, fingerprint, roles, types) "
      "VALUES (?, ?, ?, ?, ?, ?, 1, ?, ?, ?) ON CONFLICT (outputs, shape_key) DO UPDATE SET cost = excluded.cost, id = "
      "excluded.id, served = excluded.served, whole = excluded.whole, fingerprint = excluded.fingerprint, roles = "
      "excluded.roles, types = excluded.types WHERE excluded.cost < coalition_cheapest.cost");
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
    const std::string schemas = schemaSetText(c.graph), roles = coalitionRolesText(c);
    insert.bind(1, key)
        .bind(2, static_cast<std::int64_t>(c.robotCount()))
        .bind(3, static_cast<std::int64_t>(c.servedCount()))
        .bind(4, c.cost())
        .bind(5, c.graph.fingerprint)
        .bind(6, outputs)
        .bind(7, schemas)
        .bind(8, roles)
        .bind(9, shape)
        .bind(10, coalitionToText(c))
        .bind(11, shapeKey);
    insert.step();
    insert.reset();
    if (!present) {
      const std::int64_t id = db_->lastInsertRowid();  // a new row: the insert, not its conflict clause, ran
      countRow.bind(1, outputs).bind(2, shapeKey).step();
      countRow.reset();
      offerCheapest.bind(1, outputs)
          .bind(2, shapeKey)
          .bind(3, c.cost())
          .bind(4, id)
          .bind(5, static_cast<std::int64_t>(c.servedCount()))
          .bind(6, static_cast<std::int64_t>(everyServedRoleGetsAll(c)))
          .bind(7, c.graph.fingerprint)
          .bind(8, roles)
          .bind(9, coalitionTypesText(c));
      offerCheapest.step();
      offerCheapest.reset();
    }
    (present ? r.present : r.added)++;
  }
  t.commit();
  return r;
}

std::vector<CoalitionTemplate> SqliteCoalitionTables::all(SkippedRows* skipped) const {
  std::vector<CoalitionTemplate> out;
  if (!haveTable()) return out;
  SqliteStatement q(db_->handle(), "SELECT id, body FROM coalitions ORDER BY id");
  while (q.step())
    if (auto t = templateOfRow(q.integer(0), q.textView(1), skipped)) out.push_back(std::move(*t));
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

}  // namespace

CoalitionFound SqliteCoalitionTables::visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const {
  CoalitionFound found;
  if (!haveTable()) return found;
  const std::string outputs = store_rows::requiredOutputsText(filter.required);
  std::size_t shapes = 0;
  const ReadSnapshot snapshot(*db_);
  const auto offer = [&](const CoalitionCandidate& c, bool whole, std::string_view fingerprint) {
    if (store_rows::servingAccepts(filter, c.roles, whole, fingerprint)) {
      ++found.kept;
      visit(c);
    }
  };
  bool unkeyed = !cheapest_;
  if (cheapest_) {  // rows an older sbcorla added since the file was last written by this one?
    SqliteStatement q(db_->handle(), "SELECT 1 FROM coalitions WHERE outputs = ? AND shape_key IS NULL LIMIT 1");
    q.bind(1, outputs);
    unkeyed = q.step();
  }
  if (!unkeyed) {
    // One range of the clustered table: the shapes giving these types, each with its cheapest.
    SqliteStatement q(db_->handle(),
                      "SELECT id, cost, served, whole, rows, fingerprint, roles, types FROM coalition_cheapest WHERE "
                      "outputs = ?");
    q.bind(1, outputs);
    while (q.step()) {
      ++shapes;
      found.read += static_cast<std::size_t>(q.integer(4));
      offer({q.integer(0), q.real(1), static_cast<std::size_t>(q.integer(2)), q.textView(6), q.textView(7)},
            q.integer(3) != 0, q.textView(5));
    }
  } else {  // a file from before the cheapest table, opened read-only (never written)
    // In the (outputs, shape, cost, id) index's order the first row of each shape is its
    // cheapest (then oldest): no sort, and the others' bodies are never read.
    SqliteStatement q(db_->handle(),
                      "SELECT shape, id, cost, fingerprint, roles, body FROM coalitions WHERE outputs = ? "
                      "ORDER BY shape, cost, id");
    q.bind(1, outputs);
    std::string shape;
    bool taken = false;  // the shape's cheapest readable row was offered
    while (q.step()) {
      ++found.read;
      if (found.read == 1 || q.textView(0) != shape) {
        shape = q.text(0);
        ++shapes;
        taken = false;
      }
      if (taken) continue;
      // A row that cannot be read is left out, and the shape's next row taken instead, as the
      // table of the cheapest does.
      const auto c = templateOfRow(q.integer(1), q.textView(5), &found.skipped);
      if (!c) continue;
      taken = true;
      const std::string types = coalitionTypesText(*c);
      offer({q.integer(1), q.real(2), c->servedCount(), q.textView(4), types}, everyServedRoleGetsAll(*c),
            q.textView(3));
    }
  }
  found.sameShape = found.read - shapes;
  return found;
}

std::optional<CoalitionTemplate> SqliteCoalitionTables::byId(std::int64_t id, SkippedRows* skipped) const {
  if (!haveTable()) return std::nullopt;
  if (!byId_) byId_ = std::make_unique<SqliteStatement>(db_->handle(), "SELECT body FROM coalitions WHERE id = ?");
  byId_->bind(1, id);
  std::optional<CoalitionTemplate> t;
  try {
    if (byId_->step()) t = templateOfRow(id, byId_->textView(0), skipped);
  } catch (...) {
    byId_->reset();
    throw;
  }
  byId_->reset();
  return t;
}

std::size_t SqliteCoalitionTables::pruneSameShape(bool dryRun) {
  if (!haveTable()) return 0;
  const char* dearer =
      "SELECT id FROM (SELECT id, ROW_NUMBER() OVER (PARTITION BY outputs, shape ORDER BY cost, id) AS rank FROM "
      "coalitions) WHERE rank > 1";
  SqliteTransaction t(*db_);
  SqliteStatement count(db_->handle(), std::string("SELECT COUNT(*) FROM (") + dearer + ")");
  count.step();
  const auto n = static_cast<std::size_t>(count.integer(0));
  if (!dryRun) {
    db_->exec(std::string("DELETE FROM coalitions WHERE id IN (") + dearer + ")");
    if (cheapest_) db_->exec("UPDATE coalition_cheapest SET rows = 1");  // only the cheapest of each shape is left
    t.commit();
  }
  return n;
}

std::size_t SqliteCoalitionTables::size() const {
  if (!haveTable()) return 0;
  SqliteStatement q(db_->handle(), "SELECT COUNT(*) FROM coalitions");
  q.step();
  return static_cast<std::size_t>(q.integer(0));
}

}  // namespace sbcorla
