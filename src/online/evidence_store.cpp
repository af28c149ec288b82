#include "sbcorla/online/evidence_store.hpp"

#include "sbcorla/chunks/repository.hpp"
#include "sbcorla/util/sqlite.hpp"

namespace sbcorla {
namespace {

constexpr const char* kTable =
    "CREATE TABLE IF NOT EXISTS online_evidence (schema TEXT NOT NULL, robot_type TEXT NOT NULL, robot TEXT NOT NULL,"
    " trials INTEGER NOT NULL, successes INTEGER NOT NULL, PRIMARY KEY (schema, robot_type, robot))";

}  // namespace

void loadEvidence(const std::filesystem::path& file, Accommodation& into) {
  if (!std::filesystem::exists(file)) return;
  SqliteDatabase db(file, 30000, true);
  SqliteStatement has(db.handle(), "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'online_evidence'");
  if (!has.step()) return;
  SqliteStatement rows(db.handle(), "SELECT schema, robot_type, robot, trials, successes FROM online_evidence");
  while (rows.step())
    into.add({rows.text(0), rows.text(1), rows.text(2)},
             {static_cast<std::uint64_t>(rows.integer(3)), static_cast<std::uint64_t>(rows.integer(4))});
}

void saveEvidence(const std::filesystem::path& file, const std::map<Accommodation::Key, Evidence>& delta) {
  SqliteDatabase db(file);
  db.exec(kTable);
  SqliteTransaction tx(db);
  SqliteStatement upsert(
      db.handle(),
      "INSERT INTO online_evidence (schema, robot_type, robot, trials, successes) VALUES (?, ?, ?, ?, ?)"
      " ON CONFLICT (schema, robot_type, robot) DO UPDATE SET trials = trials + excluded.trials,"
      " successes = successes + excluded.successes");
  for (const auto& [key, e] : delta) {
    if (e.trials == 0) continue;
    upsert.bind(1, std::get<0>(key))
        .bind(2, std::get<1>(key))
        .bind(3, std::get<2>(key))
        .bind(4, static_cast<std::int64_t>(e.trials))
        .bind(5, static_cast<std::int64_t>(e.successes));
    upsert.step();
    upsert.reset();
  }
  tx.commit();
}

void saveLearned(const std::filesystem::path& file, Accommodation& from) {
  saveEvidence(file, from.takeNew());
  const std::vector<ChunkOutcomes> chunks = from.takeNewChunks();
  if (chunks.empty()) return;
  ChunkRepository repo(file);
  repo.recordOutcomes(chunks);
}

}  // namespace sbcorla
