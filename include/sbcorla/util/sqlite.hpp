#pragma once
/// @file sqlite.hpp
/// @brief A small RAII layer over SQLite: a connection, prepared statements that are reused,
/// and transactions that roll back unless committed. Errors throw std::runtime_error with
/// SQLite's message (SqliteBusy when a lock another connection holds outlasted the busy
/// timeout).

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace sbcorla {

/// @brief SQLite gave up waiting for a lock another connection (or process) holds: its busy
/// timeout ran out (SQLITE_BUSY). Nothing of the statement was done.
class SqliteBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief How a database file is opened.
enum class SqliteMode {
  /// Read and written, created when missing, in WAL mode (several processes at once).
  ReadWrite,
  /// An existing file, never written. In WAL mode a reader needs the `-shm` file beside the
  /// database; where it cannot be created (a read-only directory or filesystem) the file is
  /// opened Immutable instead, but only when no process can be writing it: the filesystem is
  /// mounted read-only, or the file or its directory has no write permission for anyone (so
  /// no writer, root apart, can begin: a writer needs to write the file and to create its
  /// `-wal` beside it), and no `-wal` holds changes not yet in the file (Immutable would not
  /// see them). Otherwise the open fails with a message saying why.
  ReadOnly,
  /// An existing file that nothing changes while it is open: no locks, no `-shm`, and a
  /// `-wal` is not read (SQLite's `immutable=1`). Tests force it; ReadOnly chooses it itself.
  Immutable,
};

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
  /// @brief Opens `file` as `mode` says, with a busy timeout (how long a statement waits for
  /// a lock another connection holds before it fails with SqliteBusy), so that several
  /// processes may read and write it at once.
  SqliteDatabase(const std::filesystem::path& file, int busyTimeoutMs, SqliteMode mode);
  /// @brief ReadWrite, or ReadOnly when `readOnly`.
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
  /// @brief Whether it was opened Immutable (asked for, or chosen by ReadOnly).
  [[nodiscard]] bool immutable() const { return immutable_; }
  /// @brief The busy timeout it was opened with, in milliseconds.
  [[nodiscard]] int busyTimeoutMs() const { return busyTimeoutMs_; }

 private:
  /// Opens with these flags and runs the first statement; false (nothing left open) when
  /// SQLite cannot open the file, with its message in `why`.
  bool tryOpen(const std::string& name, int flags, bool readOnly, std::string& why);
  sqlite3* db_ = nullptr;
  int busyTimeoutMs_ = 0;
  bool immutable_ = false;
};

/// @brief BEGIN IMMEDIATE on construction (the write lock is taken at once, waiting for
/// other writers), ROLLBACK on destruction unless commit() was called. Inside another
/// transaction of the connection it is a savepoint of it: committed with it, or rolled back
/// alone.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDatabase& db);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void commit();

 private:
  SqliteDatabase& db_;
  bool nested_;
  bool done_ = false;
};

}  // namespace sbcorla
