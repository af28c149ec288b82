#pragma once
// The PostgreSQL backend's tables, in the schema its location names, and their versions:
// the tables of the SQLite backend (sqlite/chunk_schema.cpp, coalition_tables.cpp,
// evidence_table.cpp) with the same columns, plus `write_tokens` (pg_session.hpp). Keys and
// other long texts are unique through md5 indexes (a B-tree entry holds at most about 2.7 kB,
// and a key can be longer; md5 collisions are not a concern for texts sbcorla writes).

#include "postgres/pg_session.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

/// ReadWrite: creates the schema and the tables when missing, or brings older ones to
/// LearnedStore::kSchemaVersion, in one transaction under an advisory lock (openers racing
/// on a new repository create it once); ReadOnly: checks they are there. Both refuse a
/// repository a newer sbcorla wrote (std::runtime_error). Returns the schema version.
int openPgSchema(PgSession& session, StoreAccess access);

/// Whether the schema holds a repository (its `meta` and `chunks` tables).
bool pgRepositoryExists(pqxx::transaction_base& t);

}  // namespace sbcorla
