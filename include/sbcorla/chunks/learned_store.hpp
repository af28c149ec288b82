#pragma once
/// @file learned_store.hpp
/// @brief Everything sbcorla learns, behind one interface: the SCS repository's first-level
/// chunks (spec section 5) with their usage figures, the coalition templates (the third
/// level) and accommodation's evidence. A store is opened from a location by the factory
/// (store_factory.hpp); the solvers and the online session receive an opened store and never
/// know where it lives. The general repository is the store; a specific repository is a
/// query (relevantTo).
///
/// Opening: ReadWrite creates a missing store and brings an older one to kSchemaVersion in
/// place, in one transaction (and refuses a store it cannot write); ReadOnly never writes and
/// never creates, and reads an older store as it is (relevantTo then scans every chunk, usage
/// figures read as zero). Both refuse a store that a newer sbcorla wrote. A write on a store
/// opened ReadOnly throws std::logic_error.
///
/// Threads: an opened store may be used from several threads at once (the portfolio's chunk
/// searches share one); each call is atomic with respect to the others on the same object.
/// Several stores (and processes) may open one location at once: each sees what the others
/// committed. A write waits for another writer's lock up to the lock timeout it was opened
/// with (StoreOptions), then throws StoreLocked, having done nothing.
///
/// Rows that cannot be read (SkippedRow: an older or foreign writer's) are left out by the
/// reads given a SkippedRows to fill, and told of there; the others throw
/// std::runtime_error naming the row.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/store_types.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

class LearnedStore {
 public:
  /// 2: keys with edges in canonical order; 3: role signatures indexed, usage figures;
  /// 4: trials and successes per chunk. Every backend numbers its format so.
  static constexpr int kSchemaVersion = 4;
  using Access = StoreAccess;

  virtual ~LearnedStore() = default;
  LearnedStore() = default;
  LearnedStore(const LearnedStore&) = delete;
  LearnedStore& operator=(const LearnedStore&) = delete;

  // --- the store itself ---
  /// @brief Where it lives, for messages: the location it was opened from, without a password.
  [[nodiscard]] virtual std::string location() const = 0;
  [[nodiscard]] virtual Access access() const = 0;
  /// @brief Whether it can be written: opened ReadWrite, or (opened ReadOnly) whether opening
  /// it ReadWrite would be allowed.
  [[nodiscard]] virtual bool writable() const = 0;
  /// @brief The schema version of the store as it was opened (older when read-only).
  [[nodiscard]] virtual int schemaVersion() const = 0;
  /// @brief The backend's own consistency check.
  [[nodiscard]] virtual bool integrityOk() const = 0;

  // --- first-level chunks ---
  /// @brief Stores the chunks in one transaction (all or none); every chunk's harvest count
  /// goes up by one, new or present (identical chunks are stored once, by key).
  virtual StoreResult storeChunks(const std::vector<FirstLevelChunk>& chunks) = 0;
  /// @brief Chunks with the given output type and/or receiving robot type (all when both
  /// are empty), in the order they were stored, with row ids and usage figures. Rows that
  /// cannot be read go to `skipped` (none given: std::runtime_error naming the first).
  [[nodiscard]] virtual std::vector<StoredChunk> queryStored(
      const std::optional<std::string>& outputType = std::nullopt,
      const std::optional<std::string>& robotType = std::nullopt, SkippedRows* skipped = nullptr) const = 0;
  /// @brief queryStored() without ids and figures.
  [[nodiscard]] std::vector<FirstLevelChunk> query(const std::optional<std::string>& outputType = std::nullopt,
                                                   const std::optional<std::string>& robotType = std::nullopt) const;
  /// @brief The chunks, in storage order, whose output type is one of `outputTypes` and each
  /// of whose roles needs (capability.hpp: roleNeeds) a subset of the schema names of some
  /// entry of `robotSchemaSets` (one per distinct robot; sorted or not). The fingerprint is
  /// not checked (ChunkLibrary does). Equal to that filter over query(); a backend finds
  /// them through its indexes. Rows that cannot be read go to `skipped` (null: throws).
  [[nodiscard]] virtual std::vector<FirstLevelChunk> relevantTo(
      const std::vector<std::string>& outputTypes, const std::vector<std::vector<std::string>>& robotSchemaSets,
      SkippedRows* skipped) const = 0;
  /// @brief relevantTo that throws for a row it cannot read.
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(
      const std::vector<std::string>& outputTypes, const std::vector<std::vector<std::string>>& robotSchemaSets) const {
    return relevantTo(outputTypes, robotSchemaSets, nullptr);
  }
  /// @brief relevantTo for the task's required types and the team's distinct schema sets.
  [[nodiscard]] std::vector<FirstLevelChunk> relevantTo(const Problem& problem, SkippedRows* skipped = nullptr) const;
  [[nodiscard]] virtual std::size_t chunkCount() const = 0;
  /// @brief Counts one use, at `unixSeconds`, of each stored chunk named by key (each key
  /// once; one transaction); keys not stored are ignored. Returns how many were counted.
  virtual std::size_t recordUse(const std::vector<std::string>& keys, std::int64_t unixSeconds) = 0;
  /// @brief recordUse now.
  std::size_t recordUse(const std::vector<std::string>& keys);
  /// @brief Adds execution evidence to the chunks' usage figures, in one transaction (all or
  /// none; std::invalid_argument unless 0 <= successes <= trials); a chunk not stored yet is
  /// stored first (harvested once), so that what was learned about it is kept.
  virtual void recordOutcomes(const std::vector<ChunkOutcomes>& outcomes) = 0;
  /// @brief The chunks with trials > 0: their (trials, successes) by key (none for an older
  /// store opened read-only).
  [[nodiscard]] virtual ChunkRecords records() const = 0;
  /// @brief Removes, in one transaction (nothing when `dryRun`, which also works read-only):
  /// 1. dominated chunks: another chunk has the same output type, fingerprint and role
  ///    signatures (role by role) and a cost lower by more than 1e-9 (relative beyond a cost
  ///    of 1; equal costs are kept);
  /// 2. with a capacity, the least useful chunks while more than `capacity` are left, least
  ///    useful first: fewer uses, then fewer harvests, then older last use, then higher
  ///    cost, then newer row; a chunk that is the last left of its (output type, receiver's
  ///    signature) pair is never removed by this step.
  virtual PruneResult prune(std::optional<std::size_t> capacity, bool dryRun) = 0;

  // --- everything one harvest or import gives ---
  /// @brief storeChunks(chunks), recordOutcomes(outcomes) and storeCoalitions(templates) in
  /// one transaction: all or none (a lock another writer takes between them cannot leave
  /// half of it stored); no outcomes or no templates: those calls are not made. The default
  /// calls them in turn, for a backend that cannot.
  virtual LearnedResult storeLearned(const std::vector<FirstLevelChunk>& chunks,
                                     const std::vector<ChunkOutcomes>& outcomes,
                                     const std::vector<CoalitionTemplate>& templates);

  /// @brief An import's storeLearned that keeps the figures: in one transaction (all or none;
  /// std::invalid_argument, before anything is written, for figures usageDefect refuses or a
  /// bad evidence row), each chunk in turn is stored with its figures when new, and when
  /// present gets them merged: harvested, used, trials and successes add, last_used is the
  /// later of the two; then the templates are stored (storeCoalitions) and the evidence rows
  /// added (addEvidence). Into an empty store it reproduces the figures exactly.
  virtual LearnedResult importLearned(const std::vector<ChunkWithUsage>& chunks,
                                      const std::vector<CoalitionTemplate>& templates,
                                      const std::vector<EvidenceRow>& evidence) = 0;

  // --- coalition templates ---
  /// @brief Stores the templates in one transaction (all or none), each once (by key).
  virtual StoreResult storeCoalitions(const std::vector<CoalitionTemplate>& templates) = 0;
  /// @brief Every template, in the order first stored; rows that cannot be read go to
  /// `skipped` (none given: throws).
  [[nodiscard]] virtual std::vector<CoalitionTemplate> allCoalitions(SkippedRows* skipped = nullptr) const = 0;
  /// @brief The templates the filter accepts that give exactly the required types and whose
  /// served roles each get all of them; of templates with the same shape (the same
  /// definitions and, role by role, the same needs and whether the role is served) only the
  /// cheapest (the oldest on a tie), which does everything the others do for less. Rows
  /// that cannot be read are left out (CoalitionFound::skipped).
  [[nodiscard]] CoalitionFound serving(const CoalitionFilter& filter) const;
  /// @brief serving() without reading the templates' bodies: each is told of as a candidate
  /// (a search parses only the few it lays, with coalitionById()). One consistent read.
  /// Rows it had to read and could not are left out (CoalitionFound::skipped).
  virtual CoalitionFound visitServing(const CoalitionFilter& filter, const CoalitionVisit& visit) const = 0;
  /// @brief The template of a candidate, read again by id; nullopt when it has gone since
  /// (another process pruned it), or when it cannot be read and `skipped` is given (it is
  /// told of there; none given: throws).
  [[nodiscard]] virtual std::optional<CoalitionTemplate> coalitionById(std::int64_t id,
                                                                       SkippedRows* skipped = nullptr) const = 0;
  [[nodiscard]] virtual std::size_t coalitionCount() const = 0;
  /// @brief Removes (or with `dryRun` counts) every template that is not the cheapest of its
  /// shape among those giving the same types (the oldest wins a tie): no search reads them.
  /// One transaction. Returns how many.
  virtual std::size_t pruneSameShape(bool dryRun) = 0;

  // --- accommodation's evidence ---
  /// @brief Every row, in no set order (none before the first addEvidence).
  [[nodiscard]] virtual std::vector<EvidenceRow> evidence() const = 0;
  /// @brief Adds each row's trials and successes to the row of its (schema, robot type,
  /// robot), in one transaction (all or none; std::invalid_argument unless 0 <= successes <=
  /// trials); rows without trials add nothing.
  virtual void addEvidence(const std::vector<EvidenceRow>& delta) = 0;
};

}  // namespace sbcorla
