#pragma once
/// @file coalition_store.hpp
/// @brief Coalition templates in the repository's SQLite file: a `coalitions` table beside
/// the first-level chunks, each template stored once (by its key), with the number of
/// times it was harvested. A repository without the table simply has no coalitions.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/repository.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteStatement;

/// @brief Each role's capability signature (capability.hpp) in role order, '*' before a
/// served role's, joined by ';': the `roles` a Candidate carries.
std::string coalitionRolesText(const CoalitionTemplate& c);
/// @brief The template's robot types in role order, joined by ' ': a Candidate's `types`.
std::string coalitionTypesText(const CoalitionTemplate& c);
/// @brief Whether every served role gets every type the template gives (a search for a task
/// needs each robot it serves to get all of the task's types).
bool everyServedRoleGetsAll(const CoalitionTemplate& c);

class CoalitionStore {
 public:
  /// @brief Opens the repository file; ReadOnly never creates the file or the table.
  /// ReadWrite also gives a file from before the shape keys (or rows an older sbcorla added)
  /// its `shape_key` column, index and table of the cheapest of each shape, in one
  /// transaction; ReadOnly never writes, and reads such a file through the shape text instead.
  explicit CoalitionStore(const std::filesystem::path& file,
                          ChunkRepository::Access access = ChunkRepository::Access::ReadWrite);
  ~CoalitionStore();
  CoalitionStore(const CoalitionStore&) = delete;
  CoalitionStore& operator=(const CoalitionStore&) = delete;

  /// @brief Stores the templates in one transaction (all or none).
  ChunkRepository::StoreResult store(const std::vector<CoalitionTemplate>& templates);
  /// @brief Every template, in the order first stored.
  [[nodiscard]] std::vector<CoalitionTemplate> all() const;
  /// @brief What a search asks of the templates it reads.
  struct Filter {
    std::vector<std::string> required;  ///< the task's types: a template must give exactly these
    /// Whether its schemas (distinct names, sorted, joined by ',') and fingerprint fit the team;
    /// empty: not checked here (a search checks the few templates it lays instead).
    std::function<bool(const std::string& schemas, const std::string& fingerprint)> definitionsOk;
    /// Whether some robot of the team can play a role needing these schemas (capability.hpp).
    std::function<bool(std::string_view signature)> playable;
  };
  /// @brief What serving() found.
  struct Found {
    std::vector<CoalitionTemplate> templates;  ///< by cost, then id (empty from visitServing)
    std::size_t read = 0;                      ///< rows with the required outputs
    std::size_t sameShape = 0;                 ///< left out: a cheaper template has the same shape
    std::size_t kept = 0;                      ///< the filter accepted (serving() returns these)
  };
  /// @brief What a search needs of a template before its body: the row id (for byId()), its
  /// cost, how many roles it serves, its roles' needs (each role's capability signature in
  /// role order, '*' before a served role's, joined by ';') and its robot types in role order
  /// (joined by ' '). The texts are valid during the visit only.
  struct Candidate {
    std::int64_t id = 0;
    double cost = 0;
    std::size_t served = 0;
    std::string_view roles, types;
  };
  /// @brief Told of each template serving() would return, in no set order.
  using Visit = std::function<void(const Candidate&)>;
  /// @brief The templates the filter accepts, found through an index on the types they give;
  /// of templates with the same shape (the same definitions and, role by role, the same needs
  /// and whether the role is served) only the cheapest, which does everything the others do
  /// for less. Only the templates returned are parsed; only the rows returned or refused by
  /// the filter are read.
  [[nodiscard]] Found serving(const Filter& filter) const;
  /// @brief serving() without reading the templates' bodies: each is told of as a Candidate,
  /// from one range of a table that keeps the cheapest of each shape (a search parses only the
  /// few it lays, with byId()). One read transaction.
  Found visitServing(const Filter& filter, const Visit& visit) const;
  /// @brief The template of a row visitServing() told of, read again by id; nullopt when the
  /// row has gone since (another process pruned it).
  [[nodiscard]] std::optional<CoalitionTemplate> byId(std::int64_t id) const;
  [[nodiscard]] std::size_t size() const;
  /// @brief Removes (or with `dryRun` counts) every template that is not the cheapest of
  /// its shape among those giving the same types (the oldest wins a tie): one search never
  /// reads them. One transaction. Returns how many.
  std::size_t pruneSameShape(bool dryRun);

 private:
  std::unique_ptr<SqliteDatabase> db_;
  bool table_ = false;
  bool cheapest_ = false;  // the file has coalition_cheapest (else serving() reads the shape texts)
  mutable std::unique_ptr<SqliteStatement> byId_;  // prepared on first use, then reused
};

}  // namespace sbcorla
