#pragma once
/// @file sqlite.hpp
/// @brief A small RAII layer over SQLite: a connection, prepared statements that are reused,
/// and transactions that roll back unless committed. Errors throw std::runtime_error with
/// SQLite's message.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace sbcorla {

class SqliteStatement {
 public:
  SqliteStatement(sqlite3* db, std::string_view sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  SqliteStatement& bind(int index, std::string_view text);
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind(int index, std::int64_t value);
  /// @brief Steps once: true while a row is available.
  bool step();
  /// @brief Resets for the next use (bindings cleared).
  void reset();
  [[nodiscard]] std::string text(int column) const;
  /// @brief The column's text without a copy: valid until the next step() or reset().
  [[nodiscard]] std::string_view textView(int column) const;
  [[nodiscard]] double real(int column) const;
  [[nodiscard]] std::int64_t integer(int column) const;
  /// @brief Whether the column of the current row is SQL NULL.
  [[nodiscard]] bool isNull(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class SqliteDatabase {
 public:
  /// @brief Opens (creating if needed) `file` in WAL mode with a busy timeout, so several
  /// processes may read and write it at once.
  /// `readOnly` opens an existing file only, and never writes it.
  explicit SqliteDatabase(const std::filesystem::path& file, int busyTimeoutMs = 30000, bool readOnly = false);
  ~SqliteDatabase();
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  void exec(std::string_view sql);
  [[nodiscard]] sqlite3* handle() const { return db_; }
  /// @brief Rows changed by the last statement.
  [[nodiscard]] int changes() const;
  /// @brief The rowid of the last row inserted on this connection.
  [[nodiscard]] std::int64_t lastInsertRowid() const;
  /// @brief True when the file cannot be written (opened read-only, or its permissions).
  [[nodiscard]] bool readOnly() const;

 private:
  sqlite3* db_ = nullptr;
};

/// @brief BEGIN IMMEDIATE on construction (the write lock is taken at once, waiting for
/// other writers), ROLLBACK on destruction unless commit() was called.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDatabase& db);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void commit();

 private:
  SqliteDatabase& db_;
  bool done_ = false;
};

}  // namespace sbcorla
