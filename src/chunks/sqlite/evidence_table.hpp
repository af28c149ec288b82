#pragma once
// The SQLite backend's table `online_evidence`: what accommodation learned, one row per
// (schema, robot type, robot), created by the first addition. Used by SqliteStore, which
// holds the connection and serialises the calls; the contracts are LearnedStore's.

#include <vector>

#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

class SqliteDatabase;

/// Every row (none when the table does not exist yet).
std::vector<EvidenceRow> readEvidence(SqliteDatabase& db);

/// Adds the rows' figures in one transaction, creating the table when needed.
void addEvidence(SqliteDatabase& db, const std::vector<EvidenceRow>& delta);

}  // namespace sbcorla
