#pragma once
// The SQLite backend's coalition templates: a `coalitions` table beside the first-level
// chunks, each template stored once (by its key) with the number of times it was harvested,
// `coalition_shapes` (an exact id per shape) and `coalition_cheapest` (the cheapest of each
// shape, clustered by the types it gives). A file without the table simply has no
// coalitions; the table is created by the first store. Used by SqliteStore, which holds the
// connection and serialises the calls; the contracts are LearnedStore's. A body that cannot
// be parsed (an older or foreign writer's row) is a SkippedRow; the table of the cheapest
// never makes one the cheapest of its shape.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteStatement;

class SqliteCoalitionTables {
 public:
  /// ReadWrite gives a file from before the shape keys (or rows an older sbcorla added) its
  /// `shape_key` column, index and table of the cheapest of each shape, in one transaction;
  /// ReadOnly never writes, and reads such a file through the shape text instead.
  SqliteCoalitionTables(SqliteDatabase& db, StoreAccess access);
  ~SqliteCoalitionTables();
  SqliteCoalitionTables(const SqliteCoalitionTables&) = delete;
  SqliteCoalitionTables& operator=(const SqliteCoalitionTables&) = delete;

  StoreResult store(const std::vector<CoalitionTemplate>& templates);
  [[nodiscard]] std::vector<CoalitionTemplate> all(SkippedRows* skipped) const;
  CoalitionFound visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const;
  [[nodiscard]] std::optional<CoalitionTemplate> byId(std::int64_t id, SkippedRows* skipped) const;
  [[nodiscard]] std::size_t size() const;
  std::size_t pruneSameShape(bool dryRun);
  /// Looks the tables up again (a transaction that created them was rolled back).
  void forgetTables();

 private:
  /// Whether the file has the table (looked up again until it has: another store on the same
  /// file may create it).
  bool haveTable() const;
  /// Creates the tables (ReadWrite, before the first store) and brings them up to date.
  void prepare();
  SqliteDatabase* db_;
  StoreAccess access_;
  mutable bool table_ = false;
  mutable bool cheapest_ = false;                  // the file has coalition_cheapest (else reads use the shape texts)
  mutable std::unique_ptr<SqliteStatement> byId_;  // prepared on first use, then reused
};

}  // namespace sbcorla
