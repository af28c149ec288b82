#include "postgres/pg_store.hpp"

#include <map>
#include <stdexcept>
#include <tuple>

#include "postgres/pg_chunks.hpp"
#include "postgres/pg_coalitions.hpp"
#include "postgres/pg_schema.hpp"
#include "postgres/pg_session.hpp"
#include "store_rows.hpp"

namespace sbcorla {

namespace {

std::vector<const FirstLevelChunk*> touched(const std::vector<FirstLevelChunk>& chunks,
                                            const std::vector<ChunkOutcomes>& outcomes) {
  std::vector<const FirstLevelChunk*> out;
  for (const FirstLevelChunk& c : chunks) out.push_back(&c);
  for (const ChunkOutcomes& o : outcomes) out.push_back(&o.chunk);
  return out;
}

void checkEvidence(const std::vector<EvidenceRow>& delta) {
  for (const EvidenceRow& e : delta)
    if (e.trials < 0 || e.successes < 0 || e.successes > e.trials)
      throw std::invalid_argument("evidence: need 0 <= successes <= trials, got " + std::to_string(e.successes) +
                                  " of " + std::to_string(e.trials));
}

/// Adds the rows (checked) to online_evidence: summed by row first (one upsert cannot touch a
/// row twice) and sorted, so that writers take the rows' locks in one order.
void upsertEvidence(pqxx::work& t, const std::vector<EvidenceRow>& delta) {
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<std::int64_t, std::int64_t>> sums;
  for (const EvidenceRow& e : delta) {
    if (e.trials == 0) continue;
    auto& [trials, successes] = sums[{e.schema, e.robotType, e.robot}];
    trials += e.trials;
    successes += e.successes;
  }
  if (sums.empty()) return;
  std::vector<std::string> schemas, types, robots;
  std::vector<std::int64_t> trials, successes;
  for (const auto& [key, figures] : sums) {
    schemas.push_back(std::get<0>(key));
    types.push_back(std::get<1>(key));
    robots.push_back(std::get<2>(key));
    trials.push_back(figures.first);
    successes.push_back(figures.second);
  }
  t.exec_params(
      "INSERT INTO online_evidence (schema, robot_type, robot, trials, successes) SELECT * FROM unnest($1::text[], "
      "$2::text[], $3::text[], $4::bigint[], $5::bigint[]) ON CONFLICT (schema, robot_type, robot) DO UPDATE SET "
      "trials = online_evidence.trials + EXCLUDED.trials, successes = online_evidence.successes + "
      "EXCLUDED.successes",
      pgArray(schemas), pgArray(types), pgArray(robots), pgArray(trials), pgArray(successes));
}

}  // namespace

StoreBackend postgresBackend() {
  StoreBackend b;
  b.scheme = "postgresql";
  b.open = [](const std::string& location, StoreAccess access,
              const StoreOptions& options) -> std::shared_ptr<LearnedStore> {
    return std::make_shared<PgStore>(location, access, options);
  };
  b.exists = [](const std::string& location) {
    PgSession session(parsePgLocation(location), StoreOptions{});
    bool exists = false;
    session.read([&](pqxx::transaction_base& t) { exists = pgRepositoryExists(t); });
    return exists;
  };
  return b;  // no file: nothing for the file checks of the commands
}

PgStore::PgStore(const std::string& location, Access access, const StoreOptions& options)
    : session_(std::make_unique<PgSession>(parsePgLocation(location), options)), access_(access) {
  lockSpace_ = session_->where().schema + ":";
  version_ = openPgSchema(*session_, access);
  session_->prepare(pg_chunks::statements());
}

PgStore::~PgStore() = default;

std::string PgStore::location() const { return session_->where().redacted; }

void PgStore::mustWrite(const char* what) const {
  if (access_ == Access::ReadOnly) throw std::logic_error(std::string("the ") + what + " was opened read-only");
}

bool PgStore::writable() const {
  if (access_ == Access::ReadWrite) return true;
  const std::lock_guard lock(mutex_);
  bool can = false;
  session_->read([&](pqxx::transaction_base& t) {
    can = t.exec("SELECT has_table_privilege('chunks', 'INSERT') AND NOT pg_is_in_recovery()")[0][0].as<bool>();
  });
  return can;
}

bool PgStore::integrityOk() const {
  const std::lock_guard lock(mutex_);
  bool ok = false;
  session_->read([&](pqxx::transaction_base& t) { ok = pg_chunks::consistent(t); });
  return ok;
}

StoreResult PgStore::storeChunks(const std::vector<FirstLevelChunk>& chunks) {
  return storeLearned(chunks, {}, {}).chunks;
}

std::vector<StoredChunk> PgStore::queryStored(const std::optional<std::string>& outputType,
                                              const std::optional<std::string>& robotType, SkippedRows* skipped) const {
  const std::lock_guard lock(mutex_);
  std::vector<StoredChunk> out;
  session_->readOne([&](pqxx::transaction_base& t) {
    SkippedRows rows;
    out = pg_chunks::queryStored(t, outputType, robotType, skipped ? &rows : nullptr);
    if (skipped) skipped->insert(skipped->end(), rows.begin(), rows.end());
  });
  return out;
}

std::vector<FirstLevelChunk> PgStore::relevantTo(const std::vector<std::string>& outputTypes,
                                                 const std::vector<std::vector<std::string>>& robotSchemaSets,
                                                 SkippedRows* skipped) const {
  const std::lock_guard lock(mutex_);
  std::vector<FirstLevelChunk> out;
  session_->readOne([&](pqxx::transaction_base& t) {
    SkippedRows rows;  // an attempt that is retried must not tell of its rows twice
    out = pg_chunks::relevantTo(t, outputTypes, robotSchemaSets, skipped ? &rows : nullptr);
    if (skipped) skipped->insert(skipped->end(), rows.begin(), rows.end());
  });
  return out;
}

std::size_t PgStore::chunkCount() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  session_->readOne([&](pqxx::transaction_base& t) { n = pg_chunks::count(t); });
  return n;
}

std::size_t PgStore::recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) {
  mustWrite("chunk repository");
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  session_->write([&](pqxx::work& t) { n = pg_chunks::recordUse(t, lockSpace_, keys, unixSeconds); });
  return n;
}

void PgStore::recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) { storeLearned({}, outcomes, {}); }

ChunkRecords PgStore::records() const {
  const std::lock_guard lock(mutex_);
  ChunkRecords out;
  session_->readOne([&](pqxx::transaction_base& t) { out = pg_chunks::records(t); });
  return out;
}

PruneResult PgStore::prune(std::optional<std::size_t> capacity, bool dryRun) {
  if (!dryRun) mustWrite("chunk repository");
  const std::lock_guard lock(mutex_);
  PruneResult r;
  if (dryRun)
    session_->read([&](pqxx::transaction_base& t) { r = pg_chunks::prune(t, capacity, true); });
  else
    session_->write([&](pqxx::work& t) { r = pg_chunks::prune(t, capacity, false); });
  return r;
}

StoreResult PgStore::storeCoalitions(const std::vector<CoalitionTemplate>& templates) {
  mustWrite("coalition store");
  return storeLearned({}, {}, templates).coalitions;
}

LearnedResult PgStore::storeLearned(const std::vector<FirstLevelChunk>& chunks,
                                    const std::vector<ChunkOutcomes>& outcomes,
                                    const std::vector<CoalitionTemplate>& templates) {
  mustWrite("repository");
  const std::lock_guard lock(mutex_);
  LearnedResult r;
  session_->write([&](pqxx::work& t) {
    r = {};
    if (!chunks.empty() || !outcomes.empty()) {
      // Everything the chunks and outcomes touch locked first, in the one order (pg_chunks.hpp).
      const pg_chunks::SignatureIds ids = pg_chunks::lockForWrite(t, lockSpace_, touched(chunks, outcomes));
      r.chunks = pg_chunks::insert(t, ids, chunks);
      pg_chunks::addOutcomes(t, ids, outcomes);
    }
    if (!templates.empty()) r.coalitions = pg_coalitions::store(t, lockSpace_, templates);
  });
  return r;
}

LearnedResult PgStore::importLearned(const std::vector<ChunkWithUsage>& chunks,
                                     const std::vector<CoalitionTemplate>& templates,
                                     const std::vector<EvidenceRow>& evidence) {
  mustWrite("repository");
  store_rows::checkImport(chunks, evidence);  // before anything is written
  std::vector<FirstLevelChunk> plain;
  for (const ChunkWithUsage& c : chunks) plain.push_back(c.chunk);
  std::vector<const FirstLevelChunk*> all;
  for (const FirstLevelChunk& c : plain) all.push_back(&c);
  const std::lock_guard lock(mutex_);
  LearnedResult r;
  session_->write([&](pqxx::work& t) {
    r = {};
    if (!plain.empty()) {
      const pg_chunks::SignatureIds ids = pg_chunks::lockForWrite(t, lockSpace_, all);
      r.chunks = pg_chunks::insert(t, ids, plain);
      pg_chunks::mergeUsage(t, chunks);
    }
    if (!templates.empty()) r.coalitions = pg_coalitions::store(t, lockSpace_, templates);
    upsertEvidence(t, evidence);
  });
  return r;
}

std::vector<CoalitionTemplate> PgStore::allCoalitions(SkippedRows* skipped) const {
  const std::lock_guard lock(mutex_);
  std::vector<CoalitionTemplate> out;
  session_->readOne([&](pqxx::transaction_base& t) {
    SkippedRows rows;
    out = pg_coalitions::all(t, skipped ? &rows : nullptr);
    if (skipped) skipped->insert(skipped->end(), rows.begin(), rows.end());
  });
  return out;
}

CoalitionFound PgStore::visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const {
  const std::lock_guard lock(mutex_);
  CoalitionFound found;
  std::vector<CoalitionCandidate> candidates;
  std::vector<std::string> texts;
  session_->readOne([&](pqxx::transaction_base& t) { found = pg_coalitions::serving(t, filter, candidates, texts); });
  for (const CoalitionCandidate& c : candidates) visit(c);  // the transaction is over: a visitor may read again
  return found;
}

std::optional<CoalitionTemplate> PgStore::coalitionById(std::int64_t id, SkippedRows* skipped) const {
  const std::lock_guard lock(mutex_);
  std::optional<CoalitionTemplate> out;
  session_->readOne([&](pqxx::transaction_base& t) {
    SkippedRows rows;
    out = pg_coalitions::byId(t, id, skipped ? &rows : nullptr);
    if (skipped) skipped->insert(skipped->end(), rows.begin(), rows.end());
  });
  return out;
}

std::size_t PgStore::coalitionCount() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  session_->readOne([&](pqxx::transaction_base& t) { n = pg_coalitions::count(t); });
  return n;
}

std::size_t PgStore::pruneSameShape(bool dryRun) {
  if (!dryRun) mustWrite("coalition store");
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  if (dryRun)
    session_->read([&](pqxx::transaction_base& t) { n = pg_coalitions::pruneSameShape(t, true); });
  else
    session_->write([&](pqxx::work& t) { n = pg_coalitions::pruneSameShape(t, false); });
  return n;
}

std::vector<EvidenceRow> PgStore::evidence() const {
  const std::lock_guard lock(mutex_);
  std::vector<EvidenceRow> out;
  session_->readOne([&](pqxx::transaction_base& t) {
    out.clear();
    for (const auto& row : t.exec("SELECT schema, robot_type, robot, trials, successes FROM online_evidence"))
      out.push_back({row[0].as<std::string>(), row[1].as<std::string>(), row[2].as<std::string>(),
                     row[3].as<std::int64_t>(), row[4].as<std::int64_t>()});
  });
  return out;
}

void PgStore::addEvidence(const std::vector<EvidenceRow>& delta) {
  mustWrite("evidence store");
  checkEvidence(delta);
  const std::lock_guard lock(mutex_);
  session_->write([&](pqxx::work& t) { upsertEvidence(t, delta); });
}

}  // namespace sbcorla
