#pragma once
/// @file coalition_store.hpp
/// @brief Coalition templates in the repository's SQLite file: a `coalitions` table beside
/// the first-level chunks, each template stored once (by its key), with the number of
/// times it was harvested. A repository without the table simply has no coalitions.

#include <filesystem>
#include <memory>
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
  [[nodiscard]] std::size_t size() const;

 private:
  std::unique_ptr<SqliteDatabase> db_;
  bool table_ = false;
};

}  // namespace sbcorla
