// SqliteChunkTables::prune: the rows read, the rules applied (store_prune.hpp), the chosen
// rows deleted, in one transaction.

#include <stdexcept>

#include "sqlite/chunk_schema.hpp"
#include "store_prune.hpp"

namespace sbcorla {

PruneResult SqliteChunkTables::prune(std::optional<std::size_t> capacity, bool dryRun) {
  if (!insert_ && !dryRun) throw std::logic_error("the chunk repository was opened read-only");
  std::optional<SqliteTransaction> t;
  if (insert_) t.emplace(*db_);  // a dry run on a writable file reads what a real one would
  const std::vector<Row> all = rows();
  std::vector<bool> removed;
  PruneResult r = choosePruned(all, capacity, removed);

  if (t && !dryRun) {
    SqliteStatement dropRoles(db_->handle(), "DELETE FROM chunk_roles WHERE chunk_id = ?");
    SqliteStatement dropChunk(db_->handle(), "DELETE FROM chunks WHERE id = ?");
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!removed[i]) continue;
      dropRoles.bind(1, all[i].id).step();
      dropRoles.reset();
      dropChunk.bind(1, all[i].id).step();
      dropChunk.reset();
    }
    db_->exec("DELETE FROM signatures WHERE id NOT IN (SELECT signature_id FROM chunk_roles)");
    db_->exec("DELETE FROM signature_schemas WHERE signature_id NOT IN (SELECT id FROM signatures)");
    t->commit();
  }
  return r;  // a dry run's transaction rolls back: nothing changed
}

}  // namespace sbcorla
