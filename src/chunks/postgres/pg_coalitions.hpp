#pragma once
// The PostgreSQL backend's coalition templates (tables `coalitions` and `coalition_shapes`:
// pg_schema.cpp), inside a transaction PgStore opened. The contracts are LearnedStore's.
// Each row keeps, besides the SQLite backend's columns, what a search asks before it reads
// a body (whether every served role gets every type, the robot types in role order), so that
// the cheapest template of each shape is one indexed query (DISTINCT ON the shape's id)
// instead of a table kept up to date by every writer. Writers lock as pg_chunks.hpp says:
// the table, the shapes in sorted order, then one advisory lock per key in sorted order.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pqxx/pqxx>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla::pg_coalitions {

StoreResult store(pqxx::work& t, const std::string& lockSpace, const std::vector<CoalitionTemplate>& templates);
std::vector<CoalitionTemplate> all(pqxx::transaction_base& t, SkippedRows* skipped);
/// The candidates a search is told of, read in one statement (the visit comes after the
/// transaction, so that a visitor may call back into the store).
CoalitionFound serving(pqxx::transaction_base& t, const CoalitionFilter& filter,
                       std::vector<CoalitionCandidate>& candidates, std::vector<std::string>& texts);
std::optional<CoalitionTemplate> byId(pqxx::transaction_base& t, std::int64_t id, SkippedRows* skipped);
std::size_t count(pqxx::transaction_base& t);
std::size_t pruneSameShape(pqxx::transaction_base& t, bool dryRun);

}  // namespace sbcorla::pg_coalitions
