#pragma once
/// @file coalition_store.hpp
/// @brief Coalition templates in the repository's SQLite file: a `coalitions` table beside
/// the first-level chunks, each template stored once (by its key), with the number of
/// times it was harvested. A repository without the table simply has no coalitions.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/repository.hpp"

namespace sbcorla {

class SqliteDatabase;

class CoalitionStore {
 public:
  /// @brief Opens the repository file; ReadOnly never creates the file or the table.
  explicit CoalitionStore(const std::filesystem::path& file,
                          ChunkRepository::Access access = ChunkRepository::Access::ReadWrite);
  ~CoalitionStore();
  CoalitionStore(const CoalitionStore&) = delete;
  CoalitionStore& operator=(const CoalitionStore&) = delete;

  /// @brief Stores the templates in one transaction (all or none).
  ChunkRepository::StoreResult store(const std::vector<CoalitionTemplate>& templates);
  /// @brief Every template, in the order first stored.
  [[nodiscard]] std::vector<CoalitionTemplate> all() const;
  /// @brief Whether a template's schemas (distinct names, sorted, joined by ',') and
  /// fingerprint fit the team.
  using DefinitionsCheck = std::function<bool(const std::string& schemas, const std::string& fingerprint)>;
  /// @brief The templates whose goals give exactly the `required` types and whose
  /// definitions `definitionsOk` accepts, found through an index on the types given: the
  /// others are never parsed.
  [[nodiscard]] std::vector<CoalitionTemplate> serving(const std::vector<std::string>& required,
                                                       const DefinitionsCheck& definitionsOk) const;
  [[nodiscard]] std::size_t size() const;

 private:
  std::unique_ptr<SqliteDatabase> db_;
  bool table_ = false;
};

}  // namespace sbcorla
