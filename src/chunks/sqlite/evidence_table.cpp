#include "sqlite/evidence_table.hpp"

#include <stdexcept>
#include <string>

#include "sbcorla/util/sqlite.hpp"

namespace sbcorla {
namespace {

constexpr const char* kTable =
    "CREATE TABLE IF NOT EXISTS online_evidence (schema TEXT NOT NULL, robot_type TEXT NOT NULL, robot TEXT NOT NULL,"
    " trials INTEGER NOT NULL, successes INTEGER NOT NULL, PRIMARY KEY (schema, robot_type, robot))";

}  // namespace

std::vector<EvidenceRow> readEvidence(SqliteDatabase& db) {
  std::vector<EvidenceRow> out;
  SqliteStatement has(db.handle(), "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'online_evidence'");
  if (!has.step()) return out;
  SqliteStatement rows(db.handle(), "SELECT schema, robot_type, robot, trials, successes FROM online_evidence");
  while (rows.step()) out.push_back({rows.text(0), rows.text(1), rows.text(2), rows.integer(3), rows.integer(4)});
  return out;
}

void addEvidence(SqliteDatabase& db, const std::vector<EvidenceRow>& delta) {
  for (const EvidenceRow& e : delta)  // checked first: a bad row leaves the table as it was
    if (e.trials < 0 || e.successes < 0 || e.successes > e.trials)
      throw std::invalid_argument("evidence: need 0 <= successes <= trials, got " + std::to_string(e.successes) +
                                  " of " + std::to_string(e.trials));
  db.exec(kTable);
  SqliteTransaction tx(db);
  SqliteStatement upsert(
      db.handle(),
      "INSERT INTO online_evidence (schema, robot_type, robot, trials, successes) VALUES (?, ?, ?, ?, ?)"
      " ON CONFLICT (schema, robot_type, robot) DO UPDATE SET trials = trials + excluded.trials,"
      " successes = successes + excluded.successes");
  for (const EvidenceRow& e : delta) {
    if (e.trials == 0) continue;
    upsert.bind(1, e.schema).bind(2, e.robotType).bind(3, e.robot).bind(4, e.trials).bind(5, e.successes);
    upsert.step();
    upsert.reset();
  }
  tx.commit();
}

}  // namespace sbcorla
