#pragma once
/// @file repository.hpp
/// @brief The SCS repository (spec section 5): first-level chunks in one SQLite file (WAL,
/// safe for several processes at once), each stored once, indexed by (output type, robot
/// type). The general repository is the file; a specific repository is a query.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla {

class SqliteDatabase;
class SqliteStatement;

class ChunkRepository {
 public:
  static constexpr int kSchemaVersion = 2;  ///< 2: keys with edges in canonical order

  enum class Access { ReadWrite, ReadOnly };

  /// @brief Opens or creates the repository; throws std::runtime_error for a file that is
  /// not one, or that a newer sbcorla wrote. ReadOnly opens an existing repository only, and
  /// never writes it (a version 1 repository is read as it is); ReadWrite also refuses a
  /// file that cannot be written.
  explicit ChunkRepository(const std::filesystem::path& file, Access access = Access::ReadWrite);
  ~ChunkRepository();
  ChunkRepository(const ChunkRepository&) = delete;
  ChunkRepository& operator=(const ChunkRepository&) = delete;

  struct StoreResult {
    std::size_t added = 0;    ///< new chunks
    std::size_t present = 0;  ///< identical chunks already stored
  };
  /// @brief Stores the chunks in one transaction (all or none).
  StoreResult store(const std::vector<FirstLevelChunk>& chunks);

  /// @brief Chunks with the given output type and/or receiving robot type (all when both
  /// are empty), in the order they were stored.
  [[nodiscard]] std::vector<FirstLevelChunk> query(const std::optional<std::string>& outputType = std::nullopt,
                                                   const std::optional<std::string>& robotType = std::nullopt) const;
  [[nodiscard]] std::size_t size() const;
  /// @brief SQLite's integrity check.
  [[nodiscard]] bool integrityOk() const;

 private:
  void migrateKeysFromVersion1();
  std::unique_ptr<SqliteDatabase> db_;
  std::unique_ptr<SqliteStatement> insert_;
};

}  // namespace sbcorla
