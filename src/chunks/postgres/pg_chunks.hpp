#pragma once
// The PostgreSQL backend's first-level chunks (tables `chunks`, `signatures`, `chunk_roles`,
// `signature_schemas`: pg_schema.cpp), inside a transaction PgStore opened. The contracts
// are LearnedStore's.
//
// Concurrent writers: a write first takes the table's ROW EXCLUSIVE lock (a prune's EXCLUSIVE
// one waits for it, and it for the prune), then upserts the signatures it needs in sorted
// order, then takes a transaction advisory lock per chunk key in sorted order, and only then
// inserts or counts its chunks, in the batch's order (the storage order). Every transaction
// takes what it waits for in that one order, so writers of overlapping batches queue up
// instead of deadlocking, and an insert never races another of the same key: each chunk is
// stored once and every harvest counted.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pqxx/pqxx>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla::pg_chunks {

/// The ids of the signatures of the chunks a write touches (by needs text).
using SignatureIds = std::map<std::string, std::int64_t>;

/// Locks for writing the chunks named (see the file comment); `lockSpace` tells one
/// repository's keys from another's in the database's advisory locks.
SignatureIds lockForWrite(pqxx::work& t, const std::string& lockSpace,
                          const std::vector<const FirstLevelChunk*>& chunks);
/// Stores the chunks (locked by lockForWrite) in order.
StoreResult insert(pqxx::work& t, const SignatureIds& signatures, const std::vector<FirstLevelChunk>& chunks);
/// Adds the outcomes (their chunks locked by lockForWrite); std::invalid_argument for a
/// bad one, before anything is written.
void addOutcomes(pqxx::work& t, const SignatureIds& signatures, const std::vector<ChunkOutcomes>& outcomes);
/// Merges each entry's figures into its chunk, which insert() has just stored or counted (one
/// harvest each, which the entry's own harvest figure replaces); the rule is
/// LearnedStore::importLearned's.
void mergeUsage(pqxx::work& t, const std::vector<ChunkWithUsage>& chunks);
std::size_t recordUse(pqxx::work& t, const std::string& lockSpace, const std::vector<std::string>& keys,
                      std::int64_t unixSeconds);
PruneResult prune(pqxx::transaction_base& t, std::optional<std::size_t> capacity, bool dryRun);

std::vector<StoredChunk> queryStored(pqxx::transaction_base& t, const std::optional<std::string>& outputType,
                                     const std::optional<std::string>& robotType, SkippedRows* skipped);
std::vector<FirstLevelChunk> relevantTo(pqxx::transaction_base& t, const std::vector<std::string>& outputTypes,
                                        const std::vector<std::vector<std::string>>& robotSchemaSets,
                                        SkippedRows* skipped);
std::size_t count(pqxx::transaction_base& t);
ChunkRecords records(pqxx::transaction_base& t);
/// Every chunk has its roles indexed, each under a signature that exists.
bool consistent(pqxx::transaction_base& t);

/// The statements prepared on every connection (PgSession::prepare).
std::vector<std::pair<std::string, std::string>> statements();

/// Takes a transaction advisory lock per key, in sorted order (`space` 1: chunks, 2: coalitions).
void lockKeys(pqxx::work& t, const std::string& lockSpace, int space, const std::vector<std::string>& keys);

}  // namespace sbcorla::pg_chunks
