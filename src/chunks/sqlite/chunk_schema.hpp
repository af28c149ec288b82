#pragma once
// The chunk tables and their upgrades (chunk_schema.cpp), shared by the parts of
// SqliteChunkTables (chunk_tables.cpp, chunk_relevant.cpp, chunk_prune.cpp).

#include <cstdint>
#include <string>
#include <vector>

#include "sbcorla/util/sqlite.hpp"
#include "sqlite/chunk_tables.hpp"
#include "store_rows.hpp"

namespace sbcorla {

namespace repository_detail {

/// The schema version in `meta` (0 when there is none).
int schemaVersionOf(SqliteDatabase& db);
/// Throws std::runtime_error naming the store when `version` is newer than this sbcorla's.
void refuseNewer(const std::string& location, int version);
/// Creates the tables of a new repository, or brings an older one to kSchemaVersion; the
/// caller holds the transaction.
void createOrUpgrade(SqliteDatabase& db, const std::string& location);

using store_rows::needsFromText;
using store_rows::needsText;

/// Writes the chunk_roles rows of a stored chunk (and the signatures they name).
class RoleIndexer {
 public:
  explicit RoleIndexer(SqliteDatabase& db);
  void index(std::int64_t chunkId, const FirstLevelChunk& chunk);

 private:
  SqliteStatement addSignature_, findSignature_, addRole_, addSchema_;
  SqliteDatabase& db_;
};

}  // namespace repository_detail
}  // namespace sbcorla
