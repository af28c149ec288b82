// SqliteChunkTables::relevantTo: the chunks a team can play, found through the signature index.

#include <algorithm>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sqlite/chunk_schema.hpp"
#include "store_rows.hpp"

namespace sbcorla {

namespace {

/// A read transaction: one snapshot for every statement of a lookup (and one lock, not one
/// per statement). Works on a read-only connection.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(SqliteDatabase& db) : db_(db) { db_.exec("BEGIN DEFERRED"); }
  ~ReadSnapshot() {
    try {
      db_.exec("COMMIT");
    } catch (...) {  // nothing was written: ending the transaction cannot lose anything
    }
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;

 private:
  SqliteDatabase& db_;
};

}  // namespace

std::vector<FirstLevelChunk> SqliteChunkTables::relevantTo(const std::vector<std::string>& outputTypes,
                                                           const std::vector<std::vector<std::string>>& robotSchemaSets,
                                                           SkippedRows* skipped) const {
  const std::vector<std::vector<std::string>> robots = store_rows::distinctSchemaSets(robotSchemaSets);
  const std::set<std::string> outputs(outputTypes.begin(), outputTypes.end());
  std::vector<FirstLevelChunk> out;
  const ReadSnapshot snapshot(*db_);
  if (!indexed()) {  // an older file opened read-only: every chunk's roles read from its body
    for (StoredChunk& s : queryStored(std::nullopt, std::nullopt, skipped)) {
      if (outputs.contains(s.chunk.outputType) && store_rows::playableBy(s.chunk, robots))
        out.push_back(std::move(s.chunk));
    }
    return out;
  }
  // The signatures some robot satisfies, through the index of signatures by schema name: a
  // signature of k names is satisfied by a robot that has all k, i.e. hits it k times. Only
  // the signatures sharing a name with some robot are read; none is parsed.
  std::unordered_set<std::int64_t> usable;
  if (!robots.empty()) {
    SqliteStatement none(db_->handle(), "SELECT id FROM signatures WHERE needs = ?");  // a role needing nothing
    if (none.bind(1, repository_detail::needsText({})).step()) usable.insert(none.integer(0));
  }
  {
    SqliteStatement bySchema(db_->handle(), "SELECT signature_id, size FROM signature_schemas WHERE schema = ?");
    for (const std::vector<std::string>& has : robots) {
      std::unordered_map<std::int64_t, std::int64_t> hits;
      for (const std::string& name : has) {
        bySchema.bind(1, name);
        while (bySchema.step())
          if (++hits[bySchema.integer(0)] == bySchema.integer(1)) usable.insert(bySchema.integer(0));
        bySchema.reset();
      }
    }
  }
  // Then the roles of those signatures, counted per chunk: a chunk all of whose roles are
  // counted is playable.
  std::unordered_map<std::int64_t, std::int64_t> playableRoles;
  {
    SqliteStatement roles(db_->handle(), "SELECT chunk_id FROM chunk_roles WHERE signature_id = ?");
    for (const std::int64_t signature : usable) {
      roles.bind(1, signature);
      while (roles.step()) ++playableRoles[roles.integer(0)];
      roles.reset();
    }
  }
  // The chunks of the required outputs (a covering index: no row of the chunks table is read)
  // all of whose roles were counted; then their bodies, in storage order.
  std::vector<std::int64_t> relevant;
  {
    SqliteStatement byOutput(db_->handle(), "SELECT id, robots FROM chunks WHERE output_type = ?");
    for (const std::string& output : outputs) {
      byOutput.bind(1, output);
      while (byOutput.step()) {
        const auto it = playableRoles.find(byOutput.integer(0));
        if (it != playableRoles.end() && it->second == byOutput.integer(1)) relevant.push_back(it->first);
      }
      byOutput.reset();
    }
  }
  std::sort(relevant.begin(), relevant.end());
  SqliteStatement body(db_->handle(), "SELECT body FROM chunks WHERE id = ?");
  for (const std::int64_t id : relevant) {
    body.bind(1, id);
    if (body.step())
      if (auto chunk = chunkOfRow(id, body.textView(0), skipped)) out.push_back(std::move(*chunk));
    body.reset();
  }
  return out;
}

}  // namespace sbcorla
