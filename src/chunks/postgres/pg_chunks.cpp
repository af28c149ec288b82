#include "postgres/pg_chunks.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "postgres/pg_session.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "store_prune.hpp"
#include "store_rows.hpp"

namespace sbcorla::pg_chunks {

namespace {

std::string_view textOf(const pqxx::field& f) { return {f.c_str(), f.size()}; }

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) (out += out.empty() ? "" : ",") += p;
  return out;
}

void checkOutcome(const ChunkOutcomes& o) {
  if (o.trials < 0 || o.successes < 0 || o.successes > o.trials)
    throw std::invalid_argument("chunk outcomes: need 0 <= successes <= trials, got " + std::to_string(o.successes) +
                                " of " + std::to_string(o.trials));
}

/// Inserts a chunk not stored yet (harvested once) with its roles; returns false, writing
/// nothing, when it is stored.
bool insertNew(pqxx::work& t, const SignatureIds& signatures, const FirstLevelChunk& c, const std::string& key) {
  const pqxx::result r = t.exec_params(
      "INSERT INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body) VALUES ($1, $2, $3, "
      "$4, $5, $6, $7, $8) ON CONFLICT ((md5(key))) DO NOTHING RETURNING id",
      key, c.outputType, c.receiverType(), fmt::format("{}", c.cost), static_cast<std::int64_t>(c.schemaCount()),
      static_cast<std::int64_t>(c.robotCount()), c.fingerprint, chunkToJson(c).dump());
  if (r.empty()) return false;
  const auto id = r[0][0].as<std::int64_t>();
  std::vector<std::int64_t> ids;
  for (const std::string& needs : store_rows::roleSignatures(c)) ids.push_back(signatures.at(needs));
  t.exec_params(
      "INSERT INTO chunk_roles (chunk_id, role, signature_id) SELECT $1, ord - 1, s FROM unnest($2::bigint[]) WITH "
      "ORDINALITY AS u(s, ord)",
      id, pgArray(ids));
  return true;
}

}  // namespace

void lockKeys(pqxx::work& t, const std::string& lockSpace, int space, const std::vector<std::string>& keys) {
  if (keys.empty()) return;
  // In one statement, in the order of the sorted subquery: every writer takes them in that order.
  t.exec_params(
      "SELECT pg_advisory_xact_lock(k) FROM (SELECT DISTINCT hashtextextended($1 || x, $2) AS k FROM "
      "unnest($3::text[]) AS x ORDER BY k) AS sorted",
      lockSpace, static_cast<std::int64_t>(space), pgArray(keys));
}

SignatureIds lockForWrite(pqxx::work& t, const std::string& lockSpace,
                          const std::vector<const FirstLevelChunk*>& chunks) {
  t.exec("LOCK TABLE chunks IN ROW EXCLUSIVE MODE");
  std::set<std::string> needs;
  std::vector<std::string> keys;
  for (const FirstLevelChunk* c : chunks) {
    for (std::string& s : store_rows::roleSignatures(*c)) needs.insert(std::move(s));
    keys.push_back(c->key());
  }
  SignatureIds ids;
  if (!needs.empty()) {
    const std::string all = pgArray(std::vector<std::string>(needs.begin(), needs.end()));
    const pqxx::result added = t.exec_params(
        "INSERT INTO signatures (needs) SELECT n FROM unnest($1::text[]) AS n ORDER BY md5(n) ON CONFLICT DO NOTHING "
        "RETURNING id, needs",
        all);
    std::vector<std::string> names;
    std::vector<std::int64_t> signatureIds, sizes;
    for (const auto& row : added) {  // a new signature: indexed under each of its schema names
      const std::vector<std::string> schemas = store_rows::needsFromText(row[1].as<std::string>());
      for (const std::string& name : schemas) {
        names.push_back(name);
        signatureIds.push_back(row[0].as<std::int64_t>());
        sizes.push_back(static_cast<std::int64_t>(schemas.size()));
      }
    }
    if (!names.empty())
      t.exec_params(
          "INSERT INTO signature_schemas (schema, signature_id, size) SELECT * FROM unnest($1::text[], $2::bigint[], "
          "$3::int[])",
          pgArray(names), pgArray(signatureIds), pgArray(sizes));
    for (const auto& row : t.exec_params(
             "SELECT id, needs FROM signatures WHERE md5(needs) IN (SELECT md5(n) FROM unnest($1::text[]) AS n)", all))
      ids[row[1].as<std::string>()] = row[0].as<std::int64_t>();
  }
  lockKeys(t, lockSpace, 1, keys);
  return ids;
}

StoreResult insert(pqxx::work& t, const SignatureIds& signatures, const std::vector<FirstLevelChunk>& chunks) {
  // The batch in a few statements, whatever its size (a round trip per chunk would cost more
  // than the writes): the new chunks inserted in the batch's order (their ids in it), then
  // one harvest counted for each other occurrence, then the new chunks' roles.
  std::map<std::string, std::int64_t> occurrences;
  std::vector<const FirstLevelChunk*> firsts;
  std::vector<std::string> keys, outputs, receivers, fingerprints, bodies, costs;
  std::vector<std::int64_t> schemas, robots;
  for (const FirstLevelChunk& c : chunks) {
    std::string key = c.key();
    if (occurrences[key]++ > 0) continue;
    firsts.push_back(&c);
    outputs.push_back(c.outputType);
    receivers.push_back(c.receiverType());
    costs.push_back(fmt::format("{}", c.cost));  // the shortest text that reads back as the same double
    schemas.push_back(static_cast<std::int64_t>(c.schemaCount()));
    robots.push_back(static_cast<std::int64_t>(c.robotCount()));
    fingerprints.push_back(c.fingerprint);
    bodies.push_back(chunkToJson(c).dump());
    keys.push_back(std::move(key));
  }
  StoreResult r;
  if (keys.empty()) return r;
  const pqxx::result added = t.exec_params(
      "INSERT INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body) SELECT k, o, rt, c, "
      "s, r, f, b FROM unnest($1::text[], $2::text[], $3::text[], $4::float8[], $5::int[], $6::int[], $7::text[], "
      "$8::text[]) WITH ORDINALITY AS u(k, o, rt, c, s, r, f, b, ord) ORDER BY ord ON CONFLICT DO NOTHING RETURNING "
      "id, key",
      pgArray(keys), pgArray(outputs), pgArray(receivers), "{" + join(costs) + "}", pgArray(schemas), pgArray(robots),
      pgArray(fingerprints), pgArray(bodies));
  std::map<std::string, std::int64_t> ids;
  for (const auto& row : added) ids[row[1].as<std::string>()] = row[0].as<std::int64_t>();
  r.added = ids.size();
  r.present = chunks.size() - r.added;
  std::vector<std::string> harvestedKeys;
  std::vector<std::int64_t> harvests;
  for (const std::string& key : keys) {
    const std::int64_t more = occurrences.at(key) - (ids.contains(key) ? 1 : 0);
    if (more == 0) continue;
    harvestedKeys.push_back(key);
    harvests.push_back(more);
  }
  if (!harvestedKeys.empty())
    t.exec_params(
        "UPDATE chunks c SET harvested = c.harvested + u.n FROM unnest($1::text[], $2::bigint[]) AS u(k, n) WHERE "
        "md5(c.key) = md5(u.k) AND c.key = u.k",
        pgArray(harvestedKeys), pgArray(harvests));
  std::vector<std::int64_t> roleChunks, roleNumbers, roleSignatures;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto it = ids.find(keys[i]);
    if (it == ids.end()) continue;
    const std::vector<std::string> needs = store_rows::roleSignatures(*firsts[i]);
    for (std::size_t role = 0; role < needs.size(); ++role) {
      roleChunks.push_back(it->second);
      roleNumbers.push_back(static_cast<std::int64_t>(role));
      roleSignatures.push_back(signatures.at(needs[role]));
    }
  }
  if (!roleChunks.empty())
    t.exec_params(
        "INSERT INTO chunk_roles (chunk_id, role, signature_id) SELECT * FROM unnest($1::bigint[], $2::int[], "
        "$3::bigint[])",
        pgArray(roleChunks), pgArray(roleNumbers), pgArray(roleSignatures));
  return r;
}

void addOutcomes(pqxx::work& t, const SignatureIds& signatures, const std::vector<ChunkOutcomes>& outcomes) {
  for (const ChunkOutcomes& o : outcomes) checkOutcome(o);
  for (const ChunkOutcomes& o : outcomes) {
    const std::string key = o.chunk.key();
    insertNew(t, signatures, o.chunk, key);  // a chunk not stored yet is stored first
    t.exec_params(
        "UPDATE chunks SET trials = trials + $1, successes = successes + $2 WHERE md5(key) = md5($3) AND key = $3",
        o.trials, o.successes, key);
  }
}

void mergeUsage(pqxx::work& t, const std::vector<ChunkWithUsage>& chunks) {
  // By key first: one UPDATE ... FROM changes a row once, and a batch may name a chunk twice.
  std::map<std::string, ChunkUsage> merged;
  for (const ChunkWithUsage& c : chunks) {
    ChunkUsage& m = merged[c.chunk.key()];
    m.harvested += c.usage.harvested - 1;
    m.used += c.usage.used;
    m.lastUsed = std::max(m.lastUsed, c.usage.lastUsed);
    m.trials += c.usage.trials;
    m.successes += c.usage.successes;
  }
  if (merged.empty()) return;
  std::vector<std::string> keys;
  std::vector<std::int64_t> harvested, used, lastUsed, trials, successes;
  for (const auto& [key, u] : merged) {
    keys.push_back(key);
    harvested.push_back(u.harvested);
    used.push_back(u.used);
    lastUsed.push_back(u.lastUsed);
    trials.push_back(u.trials);
    successes.push_back(u.successes);
  }
  t.exec_params(
      "UPDATE chunks c SET harvested = c.harvested + u.h, used = c.used + u.n, last_used = GREATEST(c.last_used, "
      "u.l), trials = c.trials + u.t, successes = c.successes + u.s FROM unnest($1::text[], $2::bigint[], "
      "$3::bigint[], $4::bigint[], $5::bigint[], $6::bigint[]) AS u(k, h, n, l, t, s) WHERE md5(c.key) = md5(u.k) "
      "AND c.key = u.k",
      pgArray(keys), pgArray(harvested), pgArray(used), pgArray(lastUsed), pgArray(trials), pgArray(successes));
}

std::size_t recordUse(pqxx::work& t, const std::string& lockSpace, const std::vector<std::string>& keys,
                      std::int64_t unixSeconds) {
  const std::set<std::string> distinct(keys.begin(), keys.end());
  const std::vector<std::string> each(distinct.begin(), distinct.end());
  t.exec("LOCK TABLE chunks IN ROW EXCLUSIVE MODE");
  lockKeys(t, lockSpace, 1, each);
  const pqxx::result r = t.exec_params(
      "UPDATE chunks SET used = used + 1, last_used = $1 WHERE md5(key) IN (SELECT md5(k) FROM unnest($2::text[]) AS "
      "k) AND key = ANY($2::text[])",
      unixSeconds, pgArray(each));
  return static_cast<std::size_t>(r.affected_rows());
}

std::vector<StoredChunk> queryStored(pqxx::transaction_base& t, const std::optional<std::string>& outputType,
                                     const std::optional<std::string>& robotType, SkippedRows* skipped) {
  // An absent filter is a NULL parameter, which accepts every row.
  const pqxx::result rows = t.exec_params(
      "SELECT id, body, harvested, used, last_used, trials, successes FROM chunks WHERE ($1::text IS NULL OR "
      "output_type = $1) AND ($2::text IS NULL OR robot_type = $2) ORDER BY id",
      outputType ? outputType->c_str() : nullptr, robotType ? robotType->c_str() : nullptr);
  std::vector<StoredChunk> out;
  for (const auto& row : rows) {
    const auto id = row[0].as<std::int64_t>();
    auto chunk = chunkOfRow(id, textOf(row[1]), skipped);
    if (!chunk) continue;
    out.push_back({id,
                   std::move(*chunk),
                   {row[2].as<std::int64_t>(), row[3].as<std::int64_t>(), row[4].as<std::int64_t>(),
                    row[5].as<std::int64_t>(), row[6].as<std::int64_t>()}});
  }
  return out;
}

std::vector<FirstLevelChunk> relevantTo(pqxx::transaction_base& t, const std::vector<std::string>& outputTypes,
                                        const std::vector<std::vector<std::string>>& robotSchemaSets,
                                        SkippedRows* skipped) {
  const std::vector<std::vector<std::string>> robots = store_rows::distinctSchemaSets(robotSchemaSets);
  std::vector<FirstLevelChunk> out;
  if (robots.empty() || outputTypes.empty()) return out;
  std::vector<std::int64_t> robot;
  std::vector<std::string> schema;
  for (std::size_t r = 0; r < robots.size(); ++r)
    for (const std::string& name : robots[r]) {
      robot.push_back(static_cast<std::int64_t>(r));
      schema.push_back(name);
    }
  // As the SQLite backend's index look-up (sqlite/chunk_relevant.cpp), in one statement: the
  // signatures some robot satisfies (it has all k names of one: k hits; or a role needing
  // nothing), the roles of those counted per chunk, and the chunks of the required outputs
  // all of whose roles were counted.
  const pqxx::result rows = t.exec_prepared("sbcorla_relevant", pgArray(robot), pgArray(schema),
                                            store_rows::needsText({}), pgArray(outputTypes));
  for (const auto& row : rows)
    if (auto chunk = chunkOfRow(row[0].as<std::int64_t>(), textOf(row[1]), skipped)) out.push_back(std::move(*chunk));
  return out;
}

std::size_t count(pqxx::transaction_base& t) { return t.exec("SELECT COUNT(*) FROM chunks")[0][0].as<std::size_t>(); }

ChunkRecords records(pqxx::transaction_base& t) {
  ChunkRecords out;
  for (const auto& row : t.exec("SELECT key, trials, successes FROM chunks WHERE trials > 0"))
    out[row[0].as<std::string>()] = {row[1].as<std::int64_t>(), row[2].as<std::int64_t>()};
  return out;
}

bool consistent(pqxx::transaction_base& t) {
  return t
      .exec(
          "SELECT NOT EXISTS (SELECT 1 FROM chunks c WHERE c.robots <> (SELECT COUNT(*) FROM chunk_roles r JOIN "
          "signatures s ON s.id = r.signature_id WHERE r.chunk_id = c.id))")[0][0]
      .as<bool>();
}

PruneResult prune(pqxx::transaction_base& t, std::optional<std::size_t> capacity, bool dryRun) {
  // A real prune holds off every writer of chunks (they take ROW EXCLUSIVE first) while it
  // reads and deletes; a dry run reads one snapshot.
  if (!dryRun) t.exec("LOCK TABLE chunks IN EXCLUSIVE MODE");
  std::vector<PruneRow> all;
  for (const auto& row :
       t.exec("SELECT id, key, output_type, fingerprint, cost, harvested, used, last_used FROM chunks ORDER BY id"))
    all.push_back({row[0].as<std::int64_t>(),
                   row[1].as<std::string>(),
                   row[2].as<std::string>(),
                   row[3].as<std::string>(),
                   row[4].as<double>(),
                   {},
                   {row[5].as<std::int64_t>(), row[6].as<std::int64_t>(), row[7].as<std::int64_t>()}});
  std::size_t at = 0;
  for (const auto& row :
       t.exec("SELECT r.chunk_id, s.needs FROM chunk_roles r JOIN signatures s ON s.id = r.signature_id ORDER BY "
              "r.chunk_id, r.role")) {
    const auto id = row[0].as<std::int64_t>();
    while (at < all.size() && all[at].id < id) ++at;
    if (at == all.size() || all[at].id != id)
      throw std::runtime_error("chunk repository: roles indexed for chunk " + std::to_string(id) +
                               ", which is missing");
    all[at].signatures.push_back(row[1].as<std::string>());
  }
  std::vector<bool> removed;
  PruneResult r = choosePruned(all, capacity, removed);
  if (!dryRun) {
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (removed[i]) ids.push_back(all[i].id);
    t.exec_params("DELETE FROM chunks WHERE id = ANY($1::bigint[])", pgArray(ids));  // their roles cascade
    t.exec("DELETE FROM signatures s WHERE NOT EXISTS (SELECT 1 FROM chunk_roles r WHERE r.signature_id = s.id)");
    t.exec("DELETE FROM signature_schemas x WHERE NOT EXISTS (SELECT 1 FROM signatures s WHERE s.id = x.signature_id)");
  }
  return r;
}

std::vector<std::pair<std::string, std::string>> statements() {
  // The relevant chunks' look-up: planned once per connection (its planning took as long as
  // running it on 10^4 chunks).
  return {{"sbcorla_relevant",
           "WITH team (robot, schema) AS (SELECT * FROM unnest($1::bigint[], $2::text[])), "
           "usable AS (SELECT s.signature_id FROM team JOIN signature_schemas s ON s.schema = team.schema "
           "GROUP BY team.robot, s.signature_id, s.size HAVING COUNT(*) = s.size "
           "UNION SELECT id FROM signatures WHERE md5(needs) = md5($3) AND needs = $3), "
           "playable AS (SELECT r.chunk_id, COUNT(*) AS roles FROM chunk_roles r JOIN usable u ON u.signature_id = "
           "r.signature_id GROUP BY r.chunk_id) "
           "SELECT c.id, c.body FROM chunks c JOIN playable p ON p.chunk_id = c.id AND p.roles = c.robots "
           "WHERE c.output_type = ANY($4::text[]) ORDER BY c.id"}};
}

}  // namespace sbcorla::pg_chunks
